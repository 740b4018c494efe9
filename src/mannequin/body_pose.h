#pragma once
// BodyPose: one mannequin's whole pose at one frame in a compact, fixed-size form that can live in
// a continuous comm (the frame cache keeps one per actor per frame, so it is small: 408 bytes) and
// that every reader - the renderer, the BVH and glTF exporters, the GUI - turns back into a Pose.
// It holds the actor's global root transform, the pelvis translation in the root frame and one
// local rotation per mannequin joint (the mannequin's other joint translations are its offsets).
#include <array>
#include <type_traits>
#include <vector>

#include "mannequin/skeleton.h"

namespace gp {

struct BodyPose {
  RigidTransform root;                          // the actor's global root transform (world)
  glm::vec3 pelvis{0.0f};                       // metres, the pelvis translation in the root frame
  std::array<glm::quat, kRoleCount> rotation;   // local joint rotations, indexed by Role

  BodyPose() { rotation.fill(glm::quat(1, 0, 0, 0)); }
  // From a Pose of a Skeleton::mannequin (23 joints; other translations are assumed to be offsets).
  static BodyPose fromPose(const Pose& p, const RigidTransform& root);
  // The Pose on `mannequin` (translations from its offsets, the pelvis from `pelvis`).
  Pose toPose(const Skeleton& mannequin) const;
  void toPose(const Skeleton& mannequin, Pose& out) const;
  // Joint transforms in world space (root applied).
  void worldTransforms(const Skeleton& mannequin, std::vector<RigidTransform>& out) const;
  bool finite() const;
};
static_assert(std::is_trivially_copyable_v<BodyPose>, "BodyPose is snapshot by memcpy");
static_assert(sizeof(BodyPose) <= 500, "BodyPose is cached every frame for every actor");

}  // namespace gp
