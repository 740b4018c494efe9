#include "mannequin/body_pose.h"

#include <cmath>

#include "comms/error.h"

namespace gp {

BodyPose BodyPose::fromPose(const Pose& p, const RigidTransform& root) {
  if (p.size() != kRoleCount) throw Error("BodyPose: a mannequin pose has " + std::to_string(kRoleCount) + " joints, not " + std::to_string(p.size()));
  BodyPose b;
  b.root = root;
  b.pelvis = p.translation[0];
  for (int i = 0; i < kRoleCount; ++i) b.rotation[static_cast<size_t>(i)] = p.rotation[static_cast<size_t>(i)];
  return b;
}

void BodyPose::toPose(const Skeleton& m, Pose& out) const {
  const size_t n = static_cast<size_t>(m.size());
  if (n != static_cast<size_t>(kRoleCount)) throw Error("BodyPose: the skeleton is not a mannequin");
  out.translation.resize(n);
  out.rotation.resize(n);
  for (size_t i = 0; i < n; ++i) {
    out.translation[i] = m[static_cast<int>(i)].offset;
    out.rotation[i] = rotation[i];
  }
  out.translation[0] = pelvis;
}

Pose BodyPose::toPose(const Skeleton& m) const {
  Pose p;
  toPose(m, p);
  return p;
}

void BodyPose::worldTransforms(const Skeleton& m, std::vector<RigidTransform>& out) const {
  forwardKinematics(m, toPose(m), out, root);
}

bool BodyPose::finite() const {
  auto fin = [](const glm::quat& q) { return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w); };
  auto fv = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!fin(root.rotation) || !fv(root.translation) || !fv(pelvis)) return false;
  for (const auto& q : rotation)
    if (!fin(q)) return false;
  return true;
}

}  // namespace gp
