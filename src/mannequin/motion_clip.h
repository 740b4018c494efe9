#pragma once
// MotionClip: a piece of motion as variably spaced keyframes of whole poses (Appendix A.3). The
// Natural Movement agent's interpolation: cubic Hermite splines for positions (Catmull-Rom tangents
// weighted for uneven key spacing) and, for orientations, the rotational equivalent - a cubic
// Bezier on the unit quaternion sphere whose end tangents are the keys' angular velocities, with
// every key stored in the hemisphere of the one before so no interpolation takes the long way.
// MotionPlayer plays clips once or looped, starting and stopping at given times, and blends each
// newly started clip in over the previous one.
#include <limits>
#include <memory>
#include <vector>

#include "mannequin/skeleton.h"

namespace gp {

enum class Playback : uint8_t { Once, Loop };

class MotionClip {
 public:
  MotionClip() = default;
  explicit MotionClip(Skeleton s) : skeleton_(std::move(s)) {}
  const Skeleton& skeleton() const { return skeleton_; }

  // Appends a key. `time` (seconds) must be later than the last key's; the pose must have one
  // entry per joint and be finite. Throws gp::Error otherwise (the clip is unchanged).
  void addKey(float time, Pose pose);
  int keyCount() const { return static_cast<int>(times_.size()); }
  float keyTime(int k) const { return times_[static_cast<size_t>(k)]; }
  const Pose& keyPose(int k) const { return poses_[static_cast<size_t>(k)]; }
  bool empty() const { return times_.empty(); }
  float startTime() const { return times_.empty() ? 0.0f : times_.front(); }
  float endTime() const { return times_.empty() ? 0.0f : times_.back(); }
  float duration() const { return endTime() - startTime(); }

  // The pose at `time` (seconds, clip time). Once: held at the first/last key outside the keys.
  // Loop: time wraps into [startTime, endTime). Requires a non-empty clip.
  void sample(float time, Pose& out, Playback mode = Playback::Once) const;
  Pose sample(float time, Playback mode = Playback::Once) const;

 private:
  void updateControls(size_t k);  // recompute the tangents/controls around key k
  Skeleton skeleton_;
  std::vector<float> times_;
  std::vector<Pose> poses_;
  // Per key, per joint: translation tangents (m/s) and the two inner Bezier rotations of the
  // segment that starts at the key.
  std::vector<std::vector<glm::vec3>> tangents_;
  std::vector<std::vector<glm::quat>> ctrlOut_, ctrlIn_;
};

// Weighted blend of two poses of the same skeleton: w = 0 gives a, w = 1 gives b (translations
// linearly, rotations by slerp along the shorter arc).
void blendPoses(const Pose& a, const Pose& b, float w, Pose& out);

// Rotation vector (axis * angle, radians) of a unit quaternion and back.
glm::vec3 rotationVector(const glm::quat& q);
glm::quat fromRotationVector(const glm::vec3& v);

// One clip scheduled on an actor.
struct ClipPlay {
  std::shared_ptr<const MotionClip> clip;
  float start = 0.0f;                                      // scene time the clip starts (s)
  float stop = std::numeric_limits<float>::infinity();     // scene time it stops (s)
  Playback mode = Playback::Once;
  float clipOffset = 0.0f;  // clip time at `start` (s, >= 0); clip time advances with scene time
  float blendIn = 0.25f;    // seconds over which it fades in over what was playing (>= 0)
};

class MotionPlayer {
 public:
  // Adds a play; plays are ordered by start time (later ones blend over earlier ones).
  void play(ClipPlay p);
  void clear() { plays_.clear(); }
  const std::vector<ClipPlay>& plays() const { return plays_; }
  // The pose at scene time `t`; false (out untouched) when no clip is active. A Once clip that has
  // ended keeps its last pose until its stop time. All clips must share one skeleton layout.
  bool sample(float t, Pose& out) const;

 private:
  std::vector<ClipPlay> plays_;
};

}  // namespace gp
