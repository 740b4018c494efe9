#include "agents/walking/straightened_walk.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

void restFootHeights(const Skeleton& s, float& ankleRest, float& toeRest) {
  const auto p = jointPositions(s, Pose::rest(s));
  const float leg = s.legLength() > 0 ? s.legLength() : 0.86f;
  const int a = s.joint(Role::LeftFoot), t = s.joint(Role::LeftToe);
  ankleRest = 0.07f * leg / 0.86f;
  toeRest = (a >= 0 && t >= 0) ? p[static_cast<size_t>(t)].y - (p[static_cast<size_t>(a)].y - ankleRest) : 0.02f;
}

FootFrame footFrame(const std::vector<RigidTransform>& fk, int ankle, int toe, float ankleRest, float toeRest) {
  FootFrame f;
  f.ankle = fk[static_cast<size_t>(ankle)].translation;
  f.toe = fk[static_cast<size_t>(toe)].translation;
  f.rotation = fk[static_cast<size_t>(ankle)].rotation;
  // Three estimates of the heading, each weighted by how level it is: the ankle's forward (z) axis
  // (degrades as the foot pitches at heel strike and toe-off), its sideways (x) axis, whose
  // (cos y, 0, -sin y) turned a quarter gives (sin y, cos y) (degrades as the foot rolls), and the
  // ankle-to-ball direction (pitch and roll turn it about a horizontal axis, so its direction on
  // the floor holds until the foot is steep). With the axes alone the weight switched between them
  // at toe-off: 12_03's right foot's yaw jumped 0.4 rad in one sample, and the body 21 cm.
  const glm::quat q = fk[static_cast<size_t>(ankle)].rotation;
  const glm::vec3 fw = q * glm::vec3(0, 0, 1), sd = q * glm::vec3(1, 0, 0);
  const glm::vec3 at = f.toe - f.ankle;
  const float al = glm::length(at);
  const glm::vec2 a{fw.x, fw.z}, b{-sd.z, sd.x}, c = al > 1e-6f ? glm::vec2(at.x, at.z) / al : glm::vec2(0.0f);
  const glm::vec2 h = a * glm::length(a) + b * glm::length(b) + c * glm::length(c);
  f.yaw = glm::length(h) > 1e-9f ? yawOf(h) : 0.0f;
  f.sole = std::min(f.ankle.y - ankleRest, f.toe.y - toeRest);
  return f;
}

StraightenedWalk StraightenedWalk::fromClip(const MotionClip& clip, const StraightenOptions& o) {
  const Skeleton& s = clip.skeleton();
  const int pelvis = s.joint(Role::Pelvis);
  const int ankle[2] = {s.joint(Role::LeftFoot), s.joint(Role::RightFoot)};
  const int toe[2] = {s.joint(Role::LeftToe), s.joint(Role::RightToe)};
  if (pelvis < 0 || ankle[0] < 0 || ankle[1] < 0 || toe[0] < 0 || toe[1] < 0 || s.legLength() <= 0)
    throw Error("walk clip: the skeleton lacks the pelvis, leg, foot or toe roles");
  const float rate = std::clamp(std::isfinite(o.sampleRate) ? o.sampleRate : 120.0f, 10.0f, 480.0f);
  const float start = std::max(clip.startTime(), std::isfinite(o.startTime) ? o.startTime : 0.0f);
  const float len = clip.endTime() - start;
  if (clip.empty() || !(len >= 0.5f))
    throw Error("walk clip: less than 0.5 s of motion after the start time " + std::to_string(start) + " s");
  StraightenedWalk w;
  w.skeleton_ = s;
  w.dt_ = 1.0f / rate;
  w.start_ = start;
  w.leg_ = s.legLength();
  const int n = static_cast<int>(std::floor(len * rate)) + 1;
  std::vector<Pose> raw(static_cast<size_t>(n));
  std::vector<glm::vec2> rawPath(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    clip.sample(start + static_cast<float>(i) * w.dt_, raw[static_cast<size_t>(i)]);
    const glm::vec3 pt = raw[static_cast<size_t>(i)].translation[static_cast<size_t>(pelvis)];
    rawPath[static_cast<size_t>(i)] = {pt.x, pt.z};
  }
  // Smoothed path (box filter over the window) and its direction.
  const float hw = std::clamp(std::isfinite(o.headingWindow) ? o.headingWindow : 0.3f, 0.05f, 2.0f);
  w.window_ = std::max(1, static_cast<int>(std::lround(hw * rate)));
  w.path_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    glm::vec2 sum{0.0f};
    int c = 0;
    for (int k = std::max(0, i - w.window_); k <= std::min(n - 1, i + w.window_); ++k, ++c) sum += rawPath[static_cast<size_t>(k)];
    w.path_[static_cast<size_t>(i)] = sum / static_cast<float>(c);
  }
  w.heading_.resize(static_cast<size_t>(n));
  float last = 0.0f;
  bool have = false;
  for (int i = 0; i < n; ++i) {
    const glm::vec2 d = rawPath[static_cast<size_t>(std::min(n - 1, i + w.window_))] -
                        rawPath[static_cast<size_t>(std::max(0, i - w.window_))];
    if (glm::length(d) > 0.01f * w.leg_) {
      last = yawOf(d);
      if (!have)
        for (int k = 0; k < i; ++k) w.heading_[static_cast<size_t>(k)] = last;
      have = true;
    }
    w.heading_[static_cast<size_t>(i)] = last;
  }
  float ankleRest = 0, toeRest = 0;
  restFootHeights(s, ankleRest, toeRest);
  w.poses_.resize(static_cast<size_t>(n));
  for (int f = 0; f < 2; ++f) w.feet_[f].resize(static_cast<size_t>(n));
  std::vector<RigidTransform> jp;
  for (int i = 0; i < n; ++i) {
    Pose p = raw[static_cast<size_t>(i)];
    const float h = w.heading_[static_cast<size_t>(i)];
    const glm::quat inv = glm::angleAxis(-h, glm::vec3(0, 1, 0));
    glm::vec3& pt = p.translation[static_cast<size_t>(pelvis)];
    const glm::vec2 c = rawPath[static_cast<size_t>(i)];
    pt = inv * (pt - glm::vec3(c.x, 0.0f, c.y));
    p.rotation[static_cast<size_t>(pelvis)] = glm::normalize(inv * p.rotation[static_cast<size_t>(pelvis)]);
    forwardKinematics(s, p, jp);
    for (int f = 0; f < 2; ++f) w.feet_[f][static_cast<size_t>(i)] = footFrame(jp, ankle[f], toe[f], ankleRest, toeRest);
    w.poses_[static_cast<size_t>(i)] = std::move(p);
  }
  return w;
}

float StraightenedWalk::pathSpeed(int a, int b) const {
  a = std::clamp(a, 0, frameCount() - 1);
  b = std::clamp(b, 0, frameCount() - 1);
  if (b <= a) return 0.0f;
  float len = 0.0f;
  for (int i = a; i < b; ++i) len += glm::length(path_[static_cast<size_t>(i + 1)] - path_[static_cast<size_t>(i)]);
  return len / (static_cast<float>(b - a) * dt_);
}

}  // namespace gp
