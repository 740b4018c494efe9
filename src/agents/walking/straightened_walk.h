#pragma once
// The straightened walk (thesis 6.2.1, "Walk transforms": the first transform, applied
// automatically). A captured walk wanders: it travels along any direction and may curve or zig-zag.
// Each frame is re-expressed in a body frame that sits under the pelvis and faces the direction of
// travel (the pelvis path's direction over a window of about one step), so that the motion is a
// walk on the spot facing +z in local coordinates. Ground then turns it back into travel.
#include <vector>

#include "agents/walking/planar_frame.h"
#include "mannequin/motion_clip.h"

namespace gp {

// One foot in the body frame of one frame (metres, root-space axes, pelvis above x = z = 0).
struct FootFrame {
  glm::vec3 ankle{0.0f};
  glm::vec3 toe{0.0f};   // the ball of the foot: the point Ground keeps still
  float yaw = 0.0f;      // radians, heading of the foot (forward and sideways axes and the ankle-to-
                         // ball direction, each weighted by how level it is)
  float sole = 0.0f;     // metres, estimated height of the sole's lowest point (root-space y)
  glm::quat rotation{1, 0, 0, 0};  // the ankle joint's root-space rotation (the foot's orientation)
  PlanarFrame planar() const { return {{toe.x, toe.z}, yaw}; }
};

struct StraightenOptions {
  float startTime = 0.0f;       // seconds into the clip where walking starts (skip a T-pose), >= 0, default 0
  float sampleRate = 120.0f;    // analysis samples per second, 10..480, default 120
  float headingWindow = 0.3f;   // seconds either side for the travel direction, 0.05..2, default 0.3
};

class StraightenedWalk {
 public:
  // The clip must be on a skeleton with the leg roles (the mannequin after importMotion). Throws
  // gp::Error when the part after startTime is shorter than 0.5 s or the roles are missing.
  static StraightenedWalk fromClip(const MotionClip& clip, const StraightenOptions& o = {});

  const Skeleton& skeleton() const { return skeleton_; }
  int frameCount() const { return static_cast<int>(poses_.size()); }
  float dt() const { return dt_; }
  float startTime() const { return start_; }
  const Pose& pose(int i) const { return poses_[static_cast<size_t>(i)]; }  // straightened
  const FootFrame& foot(int foot, int i) const { return feet_[foot][static_cast<size_t>(i)]; }
  const std::vector<FootFrame>& feet(int foot) const { return feet_[foot]; }
  // The pelvis's floor position in the clip (x, z) and the travel direction (yaw), per frame.
  glm::vec2 pelvisPath(int i) const { return path_[static_cast<size_t>(i)]; }
  float heading(int i) const { return heading_[static_cast<size_t>(i)]; }
  // The clip's own speed: length of the pelvis's floor path over [frame a, frame b] divided by the
  // time (m/s). The path is smoothed over the heading window so the sway is not counted.
  float pathSpeed(int a, int b) const;
  float legLength() const { return leg_; }

 private:
  Skeleton skeleton_;
  float dt_ = 1.0f / 120.0f, start_ = 0.0f, leg_ = 0.86f;
  int window_ = 1;
  std::vector<Pose> poses_;
  std::vector<FootFrame> feet_[2];
  std::vector<glm::vec2> path_;
  std::vector<float> heading_;
};

// The feet of a (straightened) pose; joints from the skeleton's roles. `ankleRest`, `toeRest`:
// heights of those joints above the sole in the rest pose (metres).
// `fk`: root-space joint transforms of a mannequin-like skeleton (feet forward in the rest pose).
FootFrame footFrame(const std::vector<RigidTransform>& fk, int ankle, int toe, float ankleRest, float toeRest);
// Rest heights above the sole of the ankle and toe joints of `s` (from its rest pose; the sole is
// 0.07 leg-lengths/0.86 below the ankle, as for the mannequin).
void restFootHeights(const Skeleton& s, float& ankleRest, float& toeRest);

}  // namespace gp
