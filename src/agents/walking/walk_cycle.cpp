#include "agents/walking/walk_cycle.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

WalkCycle WalkCycle::fromClip(const MotionClip& clip, const WalkCycleOptions& o, const std::string& name) {
  const StraightenedWalk w = StraightenedWalk::fromClip(clip, o.straighten);
  return fromStraightened(w, detectFootfalls(w, o.ground), name);
}

WalkCycle WalkCycle::fromStraightened(const StraightenedWalk& w, const FootfallResult& ff, const std::string& name) {
  const auto& f = ff.footfalls;
  if (f.size() < 3)
    throw Error(name + ": only " + std::to_string(f.size()) + " footfalls found; a walk cycle needs at least three");
  // The complete cycle whose middle is nearest the clip's middle.
  size_t best = 0;
  float bestD = 1e30f;
  for (size_t i = 0; i + 2 < f.size(); ++i) {
    const float mid = 0.5f * static_cast<float>(f[i].frame + f[i + 2].frame);
    const float d = std::fabs(mid - 0.5f * static_cast<float>(w.frameCount() - 1));
    if (d < bestD) bestD = d, best = i;
  }
  const int f0 = f[best].frame, f1 = f[best + 1].frame, f2 = f[best + 2].frame;
  const int n = f2 - f0;
  WalkCycle c;
  c.skeleton_ = w.skeleton();
  c.dt_ = w.dt();
  c.period_ = static_cast<float>(n) * w.dt();
  c.second_ = static_cast<float>(f1 - f0) * w.dt();
  c.first_ = f[best].foot;
  c.leg_ = w.legLength();
  c.clipSpeed_ = w.pathSpeed(f0, f2);
  // Close the loop: spread the difference between the last and first pose linearly over the cycle.
  const Pose& a = w.pose(f0);
  const Pose& b = w.pose(f2);
  c.poses_.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const float u = static_cast<float>(k) / static_cast<float>(n);
    Pose p = w.pose(f0 + k);
    for (int j = 0; j < p.size(); ++j) {
      const size_t J = static_cast<size_t>(j);
      p.translation[J] += u * (a.translation[J] - b.translation[J]);
      glm::quat d = a.rotation[J] * glm::inverse(b.rotation[J]);
      if (d.w < 0) d = -d;
      p.rotation[J] = glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), d, u) * p.rotation[J]);
    }
    c.poses_[static_cast<size_t>(k)] = std::move(p);
  }
  float ankleRest = 0, toeRest = 0;
  restFootHeights(c.skeleton_, ankleRest, toeRest);
  const int ankle[2] = {c.skeleton_.joint(Role::LeftFoot), c.skeleton_.joint(Role::RightFoot)};
  const int toe[2] = {c.skeleton_.joint(Role::LeftToe), c.skeleton_.joint(Role::RightToe)};
  for (int ft = 0; ft < 2; ++ft) c.feet_[ft].resize(static_cast<size_t>(n));
  double floorSum = 0;
  for (int k = 0; k < n; ++k) {
    const auto jp = forwardKinematics(c.skeleton_, c.poses_[static_cast<size_t>(k)]);
    for (int ft = 0; ft < 2; ++ft) c.feet_[ft][static_cast<size_t>(k)] = footFrame(jp, ankle[ft], toe[ft], ankleRest, toeRest);
    floorSum += c.feet_[c.plantedAt(static_cast<float>(k) * c.dt_)][static_cast<size_t>(k)].sole;
  }
  c.floor_ = static_cast<float>(floorSum / n);
  for (int ft = 0; ft < 2; ++ft) {
    auto& cum = c.cum_[ft];
    cum.assign(static_cast<size_t>(n) + 1, 0.0f);
    for (int k = 0; k < n; ++k) {
      const glm::vec3 a = c.feet_[ft][static_cast<size_t>(k)].toe, b = c.feet_[ft][static_cast<size_t>((k + 1) % n)].toe;
      cum[static_cast<size_t>(k) + 1] = cum[static_cast<size_t>(k)] + std::hypot(b.x - a.x, b.z - a.z);
    }
  }
  // Normal steps and Ground's travel over the cycle.
  const int x = c.first_, y = 1 - x;
  c.step_[y] = c.foot(x, c.second_).planar().inverse() * c.foot(y, c.second_).planar();
  c.step_[x] = c.foot(y, 0.0f).planar().inverse() * c.foot(x, 0.0f).planar();
  {
    PlanarFrame anchor = c.foot(x, 0.0f).planar();  // body at the origin at phase 0
    const PlanarFrame atSwitch = anchor * c.foot(x, c.second_).planar().inverse();
    anchor = atSwitch * c.foot(y, c.second_).planar();
    const PlanarFrame end = anchor * c.foot(y, 0.0f).planar().inverse();
    c.stride_ = glm::length(end.p);
  }
  // Natural peak of each foot's swing: the sole's highest point.
  for (int ft = 0; ft < 2; ++ft) {
    const float s0 = c.swingStart(ft), dur = c.swingDuration(ft);
    float best2 = -1e30f, at = 0.5f;
    const int m = std::max(2, static_cast<int>(dur / c.dt_));
    for (int i = 0; i <= m; ++i) {
      const float u = static_cast<float>(i) / static_cast<float>(m);
      const float h = c.foot(ft, s0 + u * dur).sole;
      if (h > best2) best2 = h, at = u;
    }
    c.peak_[ft] = std::clamp(at, 0.05f, 0.95f);
  }
  return c;
}

float WalkCycle::stepPeriod(int landingFoot) const {
  return landingFoot == first_ ? period_ - second_ : second_;
}

float WalkCycle::wrap(float phase) const {
  if (!std::isfinite(phase)) return 0.0f;
  float p = std::fmod(phase, period_);
  if (p < 0) p += period_;
  return p >= period_ ? 0.0f : p;
}

int WalkCycle::plantedAt(float phase) const {
  return wrap(phase) < second_ ? first_ : 1 - first_;
}

void WalkCycle::pose(float phase, Pose& out) const {
  const float s = wrap(phase) / dt_;
  const int n = static_cast<int>(poses_.size());
  const int i = std::min(n - 1, static_cast<int>(s));
  const int j = (i + 1) % n;
  const float u = std::clamp(s - static_cast<float>(i), 0.0f, 1.0f);
  const Pose& a = poses_[static_cast<size_t>(i)];
  const Pose& b = poses_[static_cast<size_t>(j)];
  out.translation.resize(a.translation.size());
  out.rotation.resize(a.rotation.size());
  for (size_t k = 0; k < a.rotation.size(); ++k) {
    out.translation[k] = glm::mix(a.translation[k], b.translation[k], u);
    glm::quat qb = b.rotation[k];
    if (glm::dot(a.rotation[k], qb) < 0) qb = -qb;
    out.rotation[k] = glm::normalize(glm::mix(a.rotation[k], qb, u));
  }
}

FootFrame WalkCycle::foot(int foot, float phase) const {
  const auto& t = feet_[foot == 1 ? 1 : 0];
  const float s = wrap(phase) / dt_;
  const int n = static_cast<int>(t.size());
  const int i = std::min(n - 1, static_cast<int>(s));
  const int j = (i + 1) % n;
  const float u = std::clamp(s - static_cast<float>(i), 0.0f, 1.0f);
  const FootFrame& a = t[static_cast<size_t>(i)];
  const FootFrame& b = t[static_cast<size_t>(j)];
  FootFrame r;
  r.ankle = glm::mix(a.ankle, b.ankle, u);
  r.toe = glm::mix(a.toe, b.toe, u);
  r.sole = a.sole + u * (b.sole - a.sole);
  r.yaw = wrapAngle(a.yaw + u * wrapAngle(b.yaw - a.yaw));
  return r;
}

glm::vec2 WalkCycle::stepVector(int landingFoot) const {
  const float ph = footfallPhase(landingFoot);
  return foot(landingFoot, ph).planar().p - foot(1 - landingFoot, ph).planar().p;
}

float WalkCycle::toePath(int foot, float p0, float p1) const {
  const auto& cum = cum_[foot == 1 ? 1 : 0];
  if (cum.empty() || !std::isfinite(p0) || !std::isfinite(p1) || p1 <= p0) return 0.0f;
  const float total = cum.back();
  auto at = [&](float p) {  // path from the start of p's cycle, plus whole cycles before it
    const float cycles = std::floor(p / period_);
    const float s = (p - cycles * period_) / dt_;
    const size_t i = std::min(cum.size() - 2, static_cast<size_t>(std::max(0.0f, s)));
    const float u = std::clamp(s - static_cast<float>(i), 0.0f, 1.0f);
    return cycles * total + cum[i] + u * (cum[i + 1] - cum[i]);
  };
  return at(p1) - at(p0);
}

float WalkCycle::stepLength() const { return 0.5f * (stepVector(0).y + stepVector(1).y); }

}  // namespace gp
