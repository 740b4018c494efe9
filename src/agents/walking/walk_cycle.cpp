#include "agents/walking/walk_cycle.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

WalkCycle WalkCycle::fromClip(const MotionClip& clip, const WalkCycleOptions& o, const std::string& name) {
  const StraightenedWalk w = StraightenedWalk::fromClip(clip, o.straighten);
  return fromStraightened(w, detectFootfalls(w, o.ground), name, o.footSmoothing);
}

// A raised-cosine window of half-width hw samples, run cyclically (the tracks are closed); yaw is
// averaged as offsets from the centre sample so the wrap at +-pi does not matter.
void WalkCycle::smoothFeet(WalkCycle& c, int hw) {
  if (hw <= 0) return;
  std::vector<float> kernel(static_cast<size_t>(2 * hw + 1));
  float ksum = 0;
  for (int i = -hw; i <= hw; ++i) {
    const float x = static_cast<float>(i) / (static_cast<float>(hw) + 1.0f);
    kernel[static_cast<size_t>(i + hw)] = 0.5f + 0.5f * std::cos(3.14159265f * x);
    ksum += kernel[static_cast<size_t>(i + hw)];
  }
  for (auto& kk : kernel) kk /= ksum;
  for (int ft = 0; ft < 2; ++ft) {
    const std::vector<FootFrame> src = c.feet_[ft];
    const int n = static_cast<int>(src.size());
    for (int k = 0; k < n; ++k) {
      FootFrame f = src[static_cast<size_t>(k)];
      glm::vec3 an{0.0f}, to{0.0f};
      float so = 0, yw = 0;
      for (int i = -hw; i <= hw; ++i) {
        const FootFrame& g = src[static_cast<size_t>(((k + i) % n + n) % n)];
        const float wk = kernel[static_cast<size_t>(i + hw)];
        an += wk * g.ankle;
        to += wk * g.toe;
        so += wk * g.sole;
        yw += wk * wrapAngle(g.yaw - f.yaw);
      }
      f.ankle = an;
      f.toe = to;
      f.sole = so;
      f.yaw = wrapAngle(f.yaw + yw);
      c.feet_[ft][static_cast<size_t>(k)] = f;
    }
  }
}

WalkCycle WalkCycle::fromStraightened(const StraightenedWalk& w, const FootfallResult& ff, const std::string& name,
                                      float footSmoothing) {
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
  // Close the loop: spread the difference between the first sample and the cycle's continuation
  // past its last sample linearly over the cycle. The continuation is extrapolated from the last
  // two samples rather than read at the next footfall: a footfall is where something changes, and
  // a capture's joints may change configuration there in one sample (12_03's retargeted thigh and
  // ankle swap 0.8-1.9 rad of twist between two samples, the foot barely moving) - closing against
  // that sample left the cycle's last and first samples 5 cm and 0.5 rad apart at the planted foot.
  auto extrapolate = [](const glm::quat& q1, const glm::quat& q0) {  // one more step of q0 -> q1
    glm::quat step = q1 * glm::inverse(q0);
    if (step.w < 0) step = -step;
    return glm::normalize(step * q1);
  };
  auto spread = [](const glm::quat& target, const glm::quat& end, float u, const glm::quat& q) {
    glm::quat d = target * glm::inverse(end);
    if (d.w < 0) d = -d;
    return glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), d, u) * q);
  };
  const Pose& a = w.pose(f0);
  const Pose& b1 = w.pose(f2 - 1);
  const Pose& b0 = w.pose(std::max(f0, f2 - 2));
  c.poses_.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const float u = static_cast<float>(k) / static_cast<float>(n);
    Pose p = w.pose(f0 + k);
    for (int j = 0; j < p.size(); ++j) {
      const size_t J = static_cast<size_t>(j);
      const glm::vec3 end = 2.0f * b1.translation[J] - b0.translation[J];
      p.translation[J] += u * (a.translation[J] - end);
      p.rotation[J] = spread(a.rotation[J], extrapolate(b1.rotation[J], b0.rotation[J]), u, p.rotation[J]);
    }
    c.poses_[static_cast<size_t>(k)] = std::move(p);
  }
  // The feet are closed the same way in foot space (root-space positions, yaw, sole height and
  // orientation of each foot), from the unclosed straightened feet: the generator's legs reach
  // them by IK, so a joint-space closure that bends a leg (spreading a twist that the thigh and
  // ankle share differently at the two ends) does not move the feet.
  for (int ft = 0; ft < 2; ++ft) {
    const FootFrame& fa = w.foot(ft, f0);
    const FootFrame& e1 = w.foot(ft, f2 - 1);
    const FootFrame& e0 = w.foot(ft, std::max(f0, f2 - 2));
    const glm::vec3 dAnkle = fa.ankle - (2.0f * e1.ankle - e0.ankle), dToe = fa.toe - (2.0f * e1.toe - e0.toe);
    const float dYaw = wrapAngle(fa.yaw - wrapAngle(e1.yaw + wrapAngle(e1.yaw - e0.yaw)));
    const float dSole = fa.sole - (2.0f * e1.sole - e0.sole);
    const glm::quat endRot = extrapolate(e1.rotation, e0.rotation);
    c.feet_[ft].resize(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      const float u = static_cast<float>(k) / static_cast<float>(n);
      FootFrame f = w.foot(ft, f0 + k);
      f.ankle += u * dAnkle;
      f.toe += u * dToe;
      f.yaw = wrapAngle(f.yaw + u * dYaw);
      f.sole += u * dSole;
      f.rotation = spread(fa.rotation, endRot, u, f.rotation);
      c.feet_[ft][static_cast<size_t>(k)] = f;
    }
  }
  const float sm = std::isfinite(footSmoothing) ? std::clamp(footSmoothing, 0.0f, 0.1f) : 0.025f;
  smoothFeet(c, std::min(static_cast<int>(std::lround(sm / c.dt_)), n / 4));
  double floorSum = 0;
  for (int k = 0; k < n; ++k) floorSum += c.feet_[c.plantedAt(static_cast<float>(k) * c.dt_)][static_cast<size_t>(k)].sole;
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
    // Normalised linear interpolation: between samples 1/120 s apart it is slerp to within
    // rounding, without slerp's acos and sines for every joint of every actor each frame.
    const glm::quat& qa = a.rotation[k];
    const glm::quat qb = glm::dot(qa, b.rotation[k]) < 0 ? -b.rotation[k] : b.rotation[k];
    out.rotation[k] = glm::normalize(qa * (1.0f - u) + qb * u);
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
  const glm::quat qb = glm::dot(a.rotation, b.rotation) < 0 ? -b.rotation : b.rotation;
  r.rotation = glm::normalize(a.rotation * (1.0f - u) + qb * u);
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
