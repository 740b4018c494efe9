#pragma once
// Skeleton, Pose and forward kinematics: the articulated figure of Appendix A.3 (the Mannequin's
// joints) and the rigs that captured motion arrives on. A Skeleton is a list of joints, parents
// before children; a Pose gives each joint a local translation and rotation; forward kinematics
// turns a pose into root-space (or world) transforms.
//
// Conventions (the thesis's and the project's): metres, y up, right-handed, the actor faces +z,
// so +x is the actor's LEFT. The mannequin's root (the origin of the actor's local frame) is at
// the hips in the rest pose; a global root transform places that frame in the world. In the rest
// pose every joint rotation is identity, the arms hang down and the feet point forward.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace gp {

// What a joint is for the mannequin. A rig's joints get roles through a RigMapping; the
// mannequin's own joints have one role each, and the mannequin's joint index equals its role.
enum class Role : uint8_t {
  Pelvis, Spine, Chest, Neck, Head, LeftEye, RightEye,
  LeftClavicle, LeftUpperArm, LeftForearm, LeftHand,
  RightClavicle, RightUpperArm, RightForearm, RightHand,
  LeftThigh, LeftShin, LeftFoot, LeftToe,
  RightThigh, RightShin, RightFoot, RightToe,
  Count,
  None = 255
};
inline constexpr int kRoleCount = static_cast<int>(Role::Count);
// snake_case names used in rig mapping files: "pelvis", "left_upper_arm", ...
const char* roleName(Role r);
std::optional<Role> roleFromName(std::string_view name);

// The four limbs that two-bone IK drives, and the end effectors of Figure A.3(b).
enum class Limb : uint8_t { LeftArm, RightArm, LeftLeg, RightLeg };
enum class EndEffector : uint8_t { LeftHand, RightHand, LeftFoot, RightFoot, Head, Pelvis };
Role endEffectorRole(EndEffector e);

// A rigid transform: p' = rotation * p + translation.
struct RigidTransform {
  glm::quat rotation{1, 0, 0, 0};
  glm::vec3 translation{0.0f};
  glm::vec3 apply(const glm::vec3& p) const { return rotation * p + translation; }
  RigidTransform operator*(const RigidTransform& b) const { return {rotation * b.rotation, rotation * b.translation + translation}; }
  RigidTransform inverse() const {
    const glm::quat inv = glm::conjugate(rotation);
    return {inv, -(inv * translation)};
  }
  glm::mat4 matrix() const;
  static RigidTransform fromMatrix(const glm::mat4& m);  // drops scale and shear
};

struct Joint {
  std::string name;
  int parent = -1;                 // index of the parent joint; -1 for the root
  glm::vec3 offset{0.0f};          // rest translation from the parent (metres, parent's axes)
  Role role = Role::None;
  bool hasEndSite = false;         // BVH End Site below this joint
  glm::vec3 endSite{0.0f};         // End Site offset (metres, this joint's axes)
};

class Skeleton {
 public:
  // Appends a joint; the parent must already exist (or be -1 for the first joint only).
  // Returns the new joint's index.
  int add(std::string name, int parent, glm::vec3 offset, Role role = Role::None);
  const std::vector<Joint>& joints() const { return joints_; }
  std::vector<Joint>& joints() { return joints_; }
  int size() const { return static_cast<int>(joints_.size()); }
  const Joint& operator[](int i) const { return joints_[static_cast<size_t>(i)]; }
  int find(std::string_view name) const;  // -1 when absent
  int joint(Role r) const;                // the joint with role r, -1 when none has it
  void setRole(int joint, Role r);        // clears r from any other joint
  std::vector<int> children(int joint) const;

  // The project's mannequin: 23 joints, one per Role, in Role order. `height` (metres, range
  // 1.0..2.5, default 1.75) scales the adult proportions uniformly (leg = thigh + shin = 0.86 m
  // at 1.75 m).
  static Skeleton mannequin(float height = 1.75f);

  // Rest-pose length thigh + shin of the left leg (or the right if the left is unmapped), from the
  // joints with the thigh, shin and foot roles; 0 when they are missing. Metres.
  float legLength() const;

 private:
  std::vector<Joint> joints_;
};

// Facts about the mannequin the rest of the system needs (all for the default 1.75 m figure scaled
// by height/1.75): the root is at the pelvis, the floor is below it.
struct MannequinDims {
  float height = 1.75f;       // metres, top of head above the soles
  float hipHeight = 0.97f;    // metres, pelvis (root) above the soles in the rest pose
  float ankleHeight = 0.07f;  // metres, ankle joint above the soles
  float toeHeight = 0.02f;    // metres, toe joint (ball of the foot) above the soles
  static MannequinDims forHeight(float height);
};

// Joint-local transforms of one moment. translation[i] replaces joint i's offset (for most joints
// it equals the offset; the root's is the pelvis position in the actor's root frame).
struct Pose {
  std::vector<glm::vec3> translation;
  std::vector<glm::quat> rotation;
  static Pose rest(const Skeleton& s);
  int size() const { return static_cast<int>(rotation.size()); }
  bool finite() const;
};

// Joint transforms relative to the root frame, premultiplied by `root` (identity: root space;
// an actor's global root transform: world space). `out` is resized to the joint count.
void forwardKinematics(const Skeleton& s, const Pose& p, std::vector<RigidTransform>& out,
                       const RigidTransform& root = {});
std::vector<RigidTransform> forwardKinematics(const Skeleton& s, const Pose& p, const RigidTransform& root = {});
// Joint positions only (convenience for tests and metrics).
std::vector<glm::vec3> jointPositions(const Skeleton& s, const Pose& p, const RigidTransform& root = {});

// A rotation whose first axis maps `from0` to `to0` and whose plane (from0, from1) maps to
// (to0, to1). Degenerate seconds fall back to the minimal rotation. Used by retargeting and IK.
glm::quat alignFrames(glm::vec3 from0, glm::vec3 from1, glm::vec3 to0, glm::vec3 to1);
// The rotation taking unit basis (x = a, y = b projected perpendicular to a) to the identity frame.
glm::quat basisFromAxes(glm::vec3 primary, glm::vec3 secondary, int primaryAxis, int secondaryAxis);

}  // namespace gp
