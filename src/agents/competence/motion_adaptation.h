#pragma once
// Motion adaptation (thesis 5.3.1): a competence's motion moved onto new contact positions.
// Each end effector is displaced by sum over contacts of (c_new - c_old) * w, where w is the largest
// falloff weight f(|p_ee(t) + p_off - c_old|) over that contact's points on the effector (so the
// grasp and the put-down of one can do not count twice, while two contacts - a ball and a shelf -
// add). p_ee(t) is the UNtransformed effector, so the adaptation is stateless and can be evaluated
// at any frame in any order (scrubbing, lazily: nothing is precomputed over the whole motion except
// each windowed point's entry and exit times). The displaced hands and feet are then reached by the
// two-bone IK of mannequin/ik.h, keeping the hand's (foot's) original world rotation.
//
// The effector points: a hand's is the centre of its palm (BodyLandmarks, as the body comms report
// it), a foot's the ankle joint. All positions are in the motion frame: the floor at y = 0 under
// the actor's start, facing +z (the root frame raised by the hip height).
#include <memory>
#include <span>
#include <vector>

#include "agents/competence/competence.h"
#include "mannequin/motion_clip.h"

namespace gp {

class MotionAdapter {
 public:
  // `clip` on Skeleton::mannequin(). Computes the window of every windowed contact point.
  MotionAdapter(std::shared_ptr<const MotionClip> clip, const Competence& c);

  const MotionClip& clip() const { return *clip_; }
  double length() const { return clip_->duration(); }  // s
  float hipHeight() const { return hip_; }
  // The root transform that puts the clip's root frame into the motion frame (floor at y = 0).
  RigidTransform motionRoot() const;

  // The untransformed pose at motion time t (s from the first frame) and an effector's point.
  void sample(double t, Pose& out) const;
  glm::vec3 effector(EndEffector e, double t) const;
  glm::vec3 effector(EndEffector e, const std::vector<RigidTransform>& motionFrameJoints) const;

  // The weight of contact point (contact, point) for an untransformed effector at `p` at time t.
  double weight(size_t contact, size_t point, const glm::vec3& p, double t) const;
  // The adapted pose at t for new contact positions (motion frame, one per contact; a contact whose
  // position equals its original has no effect). `joints` is scratch (motion-frame joints after).
  // Returns the largest IK error (m) of the displaced effectors.
  float adapt(double t, std::span<const glm::vec3> newPositions, Pose& out, std::vector<RigidTransform>& joints) const;

  // Each windowed point's [enter, leave] (s); [-inf, inf] for unwindowed points.
  std::pair<double, double> window(size_t contact, size_t point) const { return windows_[contact][point]; }

 private:
  std::shared_ptr<const MotionClip> clip_;
  Competence comp_;
  Skeleton skel_ = Skeleton::mannequin();
  float hip_;
  glm::vec3 leftPalm_, rightPalm_;
  std::vector<std::vector<std::pair<double, double>>> windows_;
};

}  // namespace gp
