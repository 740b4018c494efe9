#include "agents/body/pose_layer.h"

#include <algorithm>
#include <cmath>

namespace gp {

void blendPoseLayer(const Skeleton& s, const PoseLayer& layer, Pose& pose, RigidTransform& root) {
  if (!std::isfinite(layer.weight) || !layer.pose.finite()) return;
  const float w = std::clamp(layer.weight, 0.0f, 1.0f);
  if (w <= 0.0f) return;
  // A mannequin pose is indexed by Role, as BodyPose is; the pelvis (role 0) carries the translation.
  if (s.size() != kRoleCount || pose.size() != kRoleCount) return;
  for (size_t i = 0; i < static_cast<size_t>(kRoleCount); ++i)
    pose.rotation[i] = w >= 1.0f ? layer.pose.rotation[i] : glm::normalize(glm::slerp(pose.rotation[i], layer.pose.rotation[i], w));
  pose.translation[0] = glm::mix(pose.translation[0], layer.pose.pelvis, w);
  root.translation = glm::mix(root.translation, layer.pose.root.translation, w);
  root.rotation = w >= 1.0f ? glm::normalize(layer.pose.root.rotation) : glm::normalize(glm::slerp(root.rotation, layer.pose.root.rotation, w));
}

}  // namespace gp
