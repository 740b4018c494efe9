#pragma once
// Inverse kinematics: end-effector targets to joint rotations (Appendix A.3: motion defined in
// terms of end effectors is converted to joint motion by an IK system).
//  * Analytic two-bone IK for arms and legs. The elbow/knee is a hinge; the plane the limb bends
//    in goes through a pole point (by default the current elbow/knee, so the source motion's
//    plane is kept). A target out of reach gives a straight limb pointing at it; one closer than
//    the fully bent limb gives the fully bent limb pointing at it; both set reached = false.
//    Degenerate input (target at the shoulder, pole on the shoulder-target line) falls back to the
//    current directions; the result is never NaN.
//  * Neck and head joint limits, torso twist (spine and chest share a yaw) and head aiming.
#include <optional>

#include "mannequin/skeleton.h"

namespace gp {

// A limb as a hinge chain: upper (shoulder/hip) -> mid (elbow/knee) -> end (wrist/ankle).
struct TwoBoneChain {
  int upper = -1, mid = -1, end = -1;
  glm::vec3 hinge{1, 0, 0};  // hinge axis in the upper joint's rest frame (unit)
  float bendSign = 1.0f;     // +1: the mid rotates by +angle about the hinge when bending
  float maxBendDeg = 150.0f; // degrees, the most the hinge bends (0 = straight)
};
// The mannequin's chains: elbows bend the forearm forward, knees bend the shin backward, both about
// the joint's x axis. Needs the thigh/shin/foot (or upper_arm/forearm/hand) roles.
TwoBoneChain limbChain(const Skeleton& s, Limb limb);

struct IkResult {
  bool reached = true;  // the end joint is at the target (within 1e-5 of the limb's length)
  float error = 0.0f;   // metres, distance from the end joint to the target after solving
};

// Solves one chain in the space `world` holds (the upper joint's parent transform must be
// world[parent(upper)] - pass forwardKinematics output for the current pose). target: where the
// end joint should be. pole: a point the limb's bend should face (default: the current mid joint).
// endRotation: the end joint's wanted world rotation (default: its local rotation is kept).
// Writes pose.rotation of the upper, mid (and end) joints and updates world[] for those three.
IkResult solveTwoBone(const Skeleton& s, const TwoBoneChain& c, Pose& pose, std::vector<RigidTransform>& world,
                      const glm::vec3& target, const std::optional<glm::vec3>& pole = std::nullopt,
                      const std::optional<glm::quat>& endRotation = std::nullopt);

// Convenience for the mannequin: target (and pole) in the actor's root frame.
IkResult solveLimb(const Skeleton& s, Pose& pose, Limb limb, const glm::vec3& target,
                   const std::optional<glm::vec3>& pole = std::nullopt,
                   const std::optional<glm::quat>& endRotation = std::nullopt);

// A joint's range as yaw (about y), pitch (about x, positive = down/forward) and roll (about z),
// degrees, applied in that order: q = Ry(yaw) * Rx(pitch) * Rz(roll).
struct JointLimit {
  float yawDeg = 180.0f;       // |yaw| at most this
  float pitchDownDeg = 180.0f; // pitch at most this
  float pitchUpDeg = 180.0f;   // -pitch at most this
  float rollDeg = 180.0f;      // |roll| at most this
};
// Defaults for a relaxed adult: neck yaw 40, down 30, up 30, roll 20; head yaw 45, down 35,
// up 35, roll 25 (together about 85 degrees of head turn).
JointLimit neckLimit();
JointLimit headLimit();
glm::quat clampRotation(const glm::quat& q, const JointLimit& l);
// Yaw, pitch, roll (degrees) of q in the JointLimit convention.
glm::vec3 yawPitchRoll(const glm::quat& q);
glm::quat fromYawPitchRoll(float yawDeg, float pitchDeg, float rollDeg);
// Clamps the neck and head joints of a mannequin pose to neckLimit()/headLimit().
void clampNeckAndHead(const Skeleton& s, Pose& pose);

// Turns the shoulders: `yawDeg` (degrees, +left; clamped to +-60) shared 40 % by the spine and
// 60 % by the chest, composed with their current rotations.
void twistTorso(const Skeleton& s, Pose& pose, float yawDeg);

// Turns the head (and neck) to face `target` (actor root frame), within the limits; the torso
// turns `torsoFraction` (0..1) of the wanted yaw first (the attention manager uses 0.5: the
// shoulders turn half as far as the head). Returns the angle (degrees) still left between the
// head's forward direction and the target.
float aimHead(const Skeleton& s, Pose& pose, const glm::vec3& target, float torsoFraction = 0.0f);

}  // namespace gp
