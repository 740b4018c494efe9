#include "mannequin/motion_clip.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

glm::vec3 rotationVector(const glm::quat& qin) {
  glm::quat q = qin.w < 0 ? -qin : qin;
  const glm::vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-8f) return 2.0f * v;  // small angle: sin(a/2) ~ a/2
  const float half = std::atan2(s, q.w);
  return v * (2.0f * half / s);
}

glm::quat fromRotationVector(const glm::vec3& r) {
  const float a = glm::length(r);
  if (a < 1e-8f) return glm::normalize(glm::quat(1.0f, 0.5f * r.x, 0.5f * r.y, 0.5f * r.z));
  const float s = std::sin(0.5f * a) / a;
  return glm::quat(std::cos(0.5f * a), r.x * s, r.y * s, r.z * s);
}

namespace {
glm::quat slerpShort(const glm::quat& a, glm::quat b, float t) {
  if (glm::dot(a, b) < 0) b = -b;
  return glm::slerp(a, b, t);
}
}  // namespace

void MotionClip::addKey(float time, Pose pose) {
  if (!std::isfinite(time)) throw Error("MotionClip: key time is not finite");
  if (!times_.empty() && !(time > times_.back()))
    throw Error("MotionClip: key at " + std::to_string(time) + " s is not after the last key at " + std::to_string(times_.back()) + " s");
  if (pose.size() != skeleton_.size() || static_cast<int>(pose.translation.size()) != skeleton_.size())
    throw Error("MotionClip: key pose has " + std::to_string(pose.size()) + " joints, the skeleton " + std::to_string(skeleton_.size()));
  if (!pose.finite()) throw Error("MotionClip: key pose at " + std::to_string(time) + " s is not finite");
  for (auto& q : pose.rotation) q = glm::normalize(q);
  if (!poses_.empty()) {
    const Pose& prev = poses_.back();
    for (size_t j = 0; j < pose.rotation.size(); ++j)
      if (glm::dot(pose.rotation[j], prev.rotation[j]) < 0) pose.rotation[j] = -pose.rotation[j];
  }
  times_.push_back(time);
  poses_.push_back(std::move(pose));
  const size_t n = static_cast<size_t>(skeleton_.size());
  tangents_.emplace_back(n, glm::vec3(0.0f));
  ctrlOut_.emplace_back(poses_.back().rotation);
  ctrlIn_.emplace_back(poses_.back().rotation);
  const size_t k = times_.size() - 1;
  if (k >= 1) updateControls(k - 1);
  updateControls(k);
}

void MotionClip::updateControls(size_t k) {
  // Tangent at key k (per second): the time-weighted average of the neighbouring segments'
  // velocities, one-sided at the ends (non-uniform Catmull-Rom). Rotations use angular velocity
  // in the key's own frame.
  const size_t n = times_.size();
  const size_t nj = static_cast<size_t>(skeleton_.size());
  const bool hasPrev = k > 0, hasNext = k + 1 < n;
  const float h0 = hasPrev ? times_[k] - times_[k - 1] : 0.0f;
  const float h1 = hasNext ? times_[k + 1] - times_[k] : 0.0f;
  for (size_t j = 0; j < nj; ++j) {
    glm::vec3 v0(0.0f), v1(0.0f), w0(0.0f), w1(0.0f);
    const glm::quat& q = poses_[k].rotation[j];
    if (hasPrev) {
      v0 = (poses_[k].translation[j] - poses_[k - 1].translation[j]) / h0;
      w0 = rotationVector(glm::conjugate(poses_[k - 1].rotation[j]) * q) / h0;
    }
    if (hasNext) {
      v1 = (poses_[k + 1].translation[j] - poses_[k].translation[j]) / h1;
      w1 = rotationVector(glm::conjugate(q) * poses_[k + 1].rotation[j]) / h1;
    }
    glm::vec3 m, w;
    if (hasPrev && hasNext) {
      m = (h0 * v1 + h1 * v0) / (h0 + h1);
      w = (h0 * w1 + h1 * w0) / (h0 + h1);
    } else {
      m = hasPrev ? v0 : v1;
      w = hasPrev ? w0 : w1;
    }
    // Ends of the clip: zero velocity keeps held motion steady rather than overshooting.
    if (!hasPrev || !hasNext) {
      m = glm::vec3(0.0f);
      w = glm::vec3(0.0f);
    }
    tangents_[k][j] = m;
    // Bezier inner points: the segment leaving k and the one arriving at k.
    if (hasNext) ctrlOut_[k][j] = q * fromRotationVector(w * (h1 / 3.0f));
    if (hasPrev) ctrlIn_[k][j] = q * fromRotationVector(-w * (h0 / 3.0f));
  }
}

void MotionClip::sample(float time, Pose& out, Playback mode) const {
  const size_t n = times_.size();
  out.translation.resize(static_cast<size_t>(skeleton_.size()));
  out.rotation.resize(static_cast<size_t>(skeleton_.size()));
  if (n == 0) return;
  float t = std::isfinite(time) ? time : times_.front();
  if (mode == Playback::Loop && n > 1) {
    const float d = times_.back() - times_.front();
    t = times_.front() + std::fmod(t - times_.front(), d);
    if (t < times_.front()) t += d;
  }
  if (n == 1 || t <= times_.front()) {
    out = poses_.front();
    return;
  }
  if (t >= times_.back()) {
    out = poses_.back();
    return;
  }
  const size_t k = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  const float h = times_[k + 1] - times_[k];
  const float s = (t - times_[k]) / h;
  const float s2 = s * s, s3 = s2 * s;
  const float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const Pose& a = poses_[k];
  const Pose& b = poses_[k + 1];
  const auto& ta = tangents_[k];
  const auto& tb = tangents_[k + 1];
  const auto& ca = ctrlOut_[k];
  const auto& cb = ctrlIn_[k + 1];
  for (size_t j = 0; j < a.rotation.size(); ++j) {
    out.translation[j] = h00 * a.translation[j] + (h10 * h) * ta[j] + h01 * b.translation[j] + (h11 * h) * tb[j];
    // De Casteljau on the sphere.
    const glm::quat q01 = glm::slerp(a.rotation[j], ca[j], s);
    const glm::quat q12 = slerpShort(ca[j], cb[j], s);
    const glm::quat q23 = slerpShort(cb[j], b.rotation[j], s);
    const glm::quat r0 = slerpShort(q01, q12, s);
    const glm::quat r1 = slerpShort(q12, q23, s);
    out.rotation[j] = glm::normalize(slerpShort(r0, r1, s));
  }
}

Pose MotionClip::sample(float time, Playback mode) const {
  Pose p;
  sample(time, p, mode);
  return p;
}

void blendPoses(const Pose& a, const Pose& b, float w, Pose& out) {
  const size_t n = a.rotation.size();
  out.translation.resize(n);
  out.rotation.resize(n);
  w = std::clamp(w, 0.0f, 1.0f);
  for (size_t j = 0; j < n; ++j) {
    out.translation[j] = a.translation[j] + (b.translation[j] - a.translation[j]) * w;
    out.rotation[j] = glm::normalize(slerpShort(a.rotation[j], b.rotation[j], w));
  }
}

void MotionPlayer::play(ClipPlay p) {
  if (!p.clip || p.clip->empty()) throw Error("MotionPlayer: a play needs a clip with keys");
  if (!(p.blendIn >= 0.0f) || !std::isfinite(p.start)) throw Error("MotionPlayer: bad start or blend time");
  auto it = std::upper_bound(plays_.begin(), plays_.end(), p.start, [](float s, const ClipPlay& q) { return s < q.start; });
  plays_.insert(it, std::move(p));
}

bool MotionPlayer::sample(float t, Pose& out) const {
  // Find the newest active play that is fully blended in; start from it.
  int first = -1;
  for (int i = static_cast<int>(plays_.size()) - 1; i >= 0; --i) {
    const ClipPlay& p = plays_[static_cast<size_t>(i)];
    if (t < p.start || t >= p.stop) continue;
    first = i;
    if (p.blendIn <= 0.0f || t - p.start >= p.blendIn) break;
  }
  if (first < 0) return false;
  // Sampled straight into `out` (its buffers reused): this runs for every actor every frame.
  bool have = false;
  thread_local Pose tmp;
  for (size_t i = static_cast<size_t>(first); i < plays_.size(); ++i) {
    const ClipPlay& p = plays_[i];
    if (t < p.start || t >= p.stop) continue;
    const float clipTime = p.clip->startTime() + p.clipOffset + (t - p.start);
    if (!have) {
      p.clip->sample(clipTime, out, p.mode);
      have = true;
    } else {
      p.clip->sample(clipTime, tmp, p.mode);
      float w = p.blendIn <= 0.0f ? 1.0f : std::clamp((t - p.start) / p.blendIn, 0.0f, 1.0f);
      w = w * w * (3 - 2 * w);
      blendPoses(out, tmp, w, out);
    }
  }
  return have;
}

}  // namespace gp
