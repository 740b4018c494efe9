#pragma once
// The mannequin's eyes (Appendix A.3): given a fixation point, both eyes turn to face it. The point
// is in the head's coordinate system (origin at the head joint), or in world / actor-root
// coordinates and converted. Beyond the eye's range an eye stops at its limit and says so; the
// attention manager then decides whether the head must turn.
#include "mannequin/skeleton.h"

namespace gp {

enum class FixationSpace : uint8_t { Head, Root, World };

struct EyeLimits {
  float yawDeg = 35.0f;       // degrees left/right from straight ahead (|yaw| <= this)
  float pitchUpDeg = 25.0f;   // degrees up
  float pitchDownDeg = 35.0f; // degrees down
};

struct EyeAim {
  bool clamped[2] = {false, false};  // left, right eye: the point lies beyond the limit
  glm::vec2 yawPitchDeg[2];          // the angles set (yaw +left, pitch +down), degrees
};

// Sets the eye joints' rotations of `pose` so both look at `point`. `root` is the actor's global
// root transform (used only for FixationSpace::World). A point at an eye's centre leaves that eye
// looking straight ahead.
EyeAim aimEyes(const Skeleton& s, Pose& pose, const glm::vec3& point, FixationSpace space,
               const RigidTransform& root = {}, const EyeLimits& limits = {});

}  // namespace gp
