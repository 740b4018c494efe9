#include "agents/competence/motion_adaptation.h"

#include <cmath>
#include <limits>

#include "agents/body/mannequin_agent.h"
#include "mannequin/ik.h"
#include "mannequin/retarget.h"

namespace gp {

namespace {
constexpr double kWindowStep = 1.0 / 30.0;  // s, the resolution of window entry/exit times (a frame of the project's clips; the weight is ~0 at the edges)

std::optional<Limb> limbOf(EndEffector e) {
  switch (e) {
    case EndEffector::LeftHand: return Limb::LeftArm;
    case EndEffector::RightHand: return Limb::RightArm;
    case EndEffector::LeftFoot: return Limb::LeftLeg;
    case EndEffector::RightFoot: return Limb::RightLeg;
    default: return std::nullopt;
  }
}
}  // namespace

MotionAdapter::MotionAdapter(std::shared_ptr<const MotionClip> clip, const Competence& c)
    : clip_(std::move(clip)), comp_(c), hip_(mannequinHipHeight(skel_)) {
  const BodyLandmarks lm = BodyLandmarks::forHeight(1.75f);
  leftPalm_ = lm.leftPalm;
  rightPalm_ = lm.rightPalm;
  const double inf = std::numeric_limits<double>::infinity();
  windows_.resize(comp_.contacts.size());
  Pose pose;
  std::vector<RigidTransform> joints;
  const double len = length();
  for (size_t i = 0; i < comp_.contacts.size(); ++i) {
    const ContactArg& a = comp_.contacts[i];
    for (const ContactPoint& p : a.points) {
      if (!p.window) {
        windows_[i].push_back({-inf, inf});
        continue;
      }
      auto inside = [&](double t) {
        sample(t, pose);
        forwardKinematics(skel_, pose, joints, motionRoot());
        return glm::length(effector(p.effector, joints) + p.offset - a.position) < p.radius;
      };
      double lo = std::clamp(p.time, 0.0, len), hi = lo;
      while (lo > 0 && inside(lo - kWindowStep)) lo -= kWindowStep;
      while (hi < len && inside(hi + kWindowStep)) hi += kWindowStep;
      windows_[i].push_back({lo - kWindowStep, hi + kWindowStep});
    }
  }
}

RigidTransform MotionAdapter::motionRoot() const { return RigidTransform{glm::quat(1, 0, 0, 0), glm::vec3(0, hip_, 0)}; }

void MotionAdapter::sample(double t, Pose& out) const {
  clip_->sample(static_cast<float>(clip_->startTime() + std::clamp(t, 0.0, length())), out, Playback::Once);
}

glm::vec3 MotionAdapter::effector(EndEffector e, const std::vector<RigidTransform>& j) const {
  switch (e) {
    case EndEffector::LeftHand: return j[static_cast<size_t>(Role::LeftHand)].apply(leftPalm_);
    case EndEffector::RightHand: return j[static_cast<size_t>(Role::RightHand)].apply(rightPalm_);
    default: return j[static_cast<size_t>(endEffectorRole(e))].translation;
  }
}

glm::vec3 MotionAdapter::effector(EndEffector e, double t) const {
  Pose pose;
  std::vector<RigidTransform> joints;
  sample(t, pose);
  forwardKinematics(skel_, pose, joints, motionRoot());
  return effector(e, joints);
}

double MotionAdapter::weight(size_t contact, size_t point, const glm::vec3& p, double t) const {
  const ContactArg& a = comp_.contacts[contact];
  const ContactPoint& q = a.points[point];
  const auto [lo, hi] = windows_[contact][point];
  if (t < lo || t > hi) return 0;
  return falloffWeight(q.falloff, glm::length(p + q.offset - a.position), q.radius);
}

float MotionAdapter::adapt(double t, std::span<const glm::vec3> newPositions, Pose& out, std::vector<RigidTransform>& joints) const {
  sample(t, out);
  forwardKinematics(skel_, out, joints, motionRoot());
  float worst = 0;
  constexpr EndEffector kEffectors[] = {EndEffector::LeftHand, EndEffector::RightHand, EndEffector::LeftFoot, EndEffector::RightFoot};
  for (EndEffector e : kEffectors) {
    glm::vec3 disp(0.0f);
    bool any = false;
    const glm::vec3 p = effector(e, joints);
    for (size_t i = 0; i < comp_.contacts.size() && i < newPositions.size(); ++i) {
      const ContactArg& a = comp_.contacts[i];
      const glm::vec3 d = newPositions[i] - a.position;
      if (d == glm::vec3(0.0f)) continue;
      double w = 0;
      for (size_t k = 0; k < a.points.size(); ++k)
        if (a.points[k].effector == e) w = std::max(w, weight(i, k, p, t));
      if (w > 0) {
        disp += d * static_cast<float>(w);
        any = true;
      }
    }
    if (!any) continue;
    const Limb limb = *limbOf(e);
    const TwoBoneChain chain = limbChain(skel_, limb);
    const glm::vec3 endPos = joints[static_cast<size_t>(chain.end)].translation;
    const glm::quat endRot = joints[static_cast<size_t>(chain.end)].rotation;
    const IkResult r = solveTwoBone(skel_, chain, out, joints, endPos + disp, std::nullopt, endRot);
    worst = std::max(worst, r.error);
  }
  return worst;
}

}  // namespace gp
