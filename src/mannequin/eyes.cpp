#include "mannequin/eyes.h"

#include <algorithm>
#include <cmath>

#include "mannequin/ik.h"

namespace gp {

namespace {

// The head joint's transform in root space: forwardKinematics's products along the head's chain
// only, in the same order (so the same bits), without the rest of the body or an allocation - this
// runs for every actor every frame.
RigidTransform headInRoot(const Skeleton& s, const Pose& pose, int head) {
  int chain[64];
  int n = 0;
  int j = head;
  for (; j >= 0 && n < 64; j = s[j].parent) chain[n++] = j;
  if (j >= 0) return forwardKinematics(s, pose)[static_cast<size_t>(head)];  // a chain deeper than any body
  RigidTransform t;
  for (int k = n - 1; k >= 0; --k) {
    const auto i = static_cast<size_t>(chain[k]);
    const RigidTransform local{pose.rotation[i], pose.translation[i]};
    t = k == n - 1 ? RigidTransform{} * local : t * local;
  }
  return t;
}

}  // namespace

EyeAim aimEyes(const Skeleton& s, Pose& pose, const glm::vec3& pointIn, FixationSpace space, const RigidTransform& root,
               const EyeLimits& lim) {
  EyeAim out;
  const int head = s.joint(Role::Head);
  const int eyes[2] = {s.joint(Role::LeftEye), s.joint(Role::RightEye)};
  if (head < 0) return out;
  if (!std::isfinite(pointIn.x) || !std::isfinite(pointIn.y) || !std::isfinite(pointIn.z)) return out;
  // The point in head coordinates.
  glm::vec3 p = pointIn;
  if (space != FixationSpace::Head) {
    glm::vec3 pr = space == FixationSpace::World ? root.inverse().apply(pointIn) : pointIn;
    p = headInRoot(s, pose, head).inverse().apply(pr);
  }
  for (int i = 0; i < 2; ++i) {
    if (eyes[i] < 0 || s[eyes[i]].parent != head) continue;
    const size_t e = static_cast<size_t>(eyes[i]);
    const glm::vec3 d = p - pose.translation[e];  // in the head frame (the eye's rest frame)
    const float horiz = std::sqrt(d.x * d.x + d.z * d.z);
    float yaw = 0, pitch = 0;
    if (horiz + std::fabs(d.y) > 1e-6f) {
      yaw = glm::degrees(std::atan2(d.x, d.z));
      pitch = glm::degrees(std::atan2(-d.y, horiz));
    }
    const float cy = std::clamp(yaw, -lim.yawDeg, lim.yawDeg);
    const float cp = std::clamp(pitch, -lim.pitchUpDeg, lim.pitchDownDeg);
    out.clamped[i] = cy != yaw || cp != pitch;
    out.yawPitchDeg[i] = {cy, cp};
    pose.rotation[e] = fromYawPitchRoll(cy, cp, 0.0f);
  }
  return out;
}

}  // namespace gp
