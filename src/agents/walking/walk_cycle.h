#pragma once
// WalkCycle: one gait cycle (two steps, from a footfall to the next footfall of the same foot)
// cut from a straightened walk, closed into a loop, and measured: period, step period, stride and
// step length, step width and the speed Ground gives it. The walk generator plays it.
#include <vector>

#include "agents/walking/footfall_detector.h"

namespace gp {

struct WalkCycleOptions {
  StraightenOptions straighten;  // start time, sampling, heading window
  GroundParams ground{0.0f};     // legLength 0 = the clip's
  // Half-width of the raised-cosine filter run (cyclically) over the cycle's foot tracks, seconds;
  // 0..0.1, default 0.025. The planted foot's track moves the body: a capture's sample-to-sample
  // jitter in it (02_02's toes: a few mm per sample) would shake the body, most visibly at a
  // footfall, where the track that moves it changes.
  float footSmoothing = 0.025f;
};

class WalkCycle {
 public:
  // Straightens `clip`, detects its footfalls and cuts the complete cycle nearest the middle of the
  // clip. Throws gp::Error (naming `name`) when fewer than three footfalls are found.
  static WalkCycle fromClip(const MotionClip& clip, const WalkCycleOptions& o = {}, const std::string& name = "walk clip");
  static WalkCycle fromStraightened(const StraightenedWalk& w, const FootfallResult& f, const std::string& name = "walk clip",
                                    float footSmoothing = 0.025f);

  const Skeleton& skeleton() const { return skeleton_; }
  float period() const { return period_; }          // seconds, one cycle (two steps)
  int firstFoot() const { return first_; }          // the foot that lands at phase 0
  float footfallPhase(int foot) const { return foot == first_ ? 0.0f : second_; }  // seconds
  float stepPeriod(int landingFoot) const;          // seconds from the other foot's footfall to this one's
  int plantedAt(float phase) const;                 // Ground's schedule over the cycle
  float legLength() const { return leg_; }
  float floorY() const { return floor_; }           // root-space y of the floor under the cycle (m)

  // The straightened pose and feet at `phase` (seconds, wrapped into [0, period)).
  void pose(float phase, Pose& out) const;
  FootFrame foot(int foot, float phase) const;
  // The landing foot's planar frame relative to the planted (other) foot at its footfall.
  PlanarFrame normalStep(int landingFoot) const { return step_[landingFoot]; }
  float stepLength() const;   // mean forward component of the two normal steps, body frame (m)
  // The landing foot's toe minus the planted foot's toe at the landing, body frame (x left, z forward).
  glm::vec2 stepVector(int landingFoot) const;
  float strideLength() const { return stride_; }   // Ground's travel over one cycle (m)
  float speed() const { return period_ > 0 ? stride_ / period_ : 0.0f; }  // m/s
  float clipSpeed() const { return clipSpeed_; }   // the source's pelvis speed over the cycle (m/s)
  // A foot's swing (not planted) as phases: lift (the other foot's footfall), landing, and the
  // natural time of its highest sole point as a fraction of the swing (0..1).
  float swingStart(int foot) const { return footfallPhase(1 - foot); }
  float swingDuration(int foot) const { return stepPeriod(foot); }
  float naturalPeak(int foot) const { return peak_[foot]; }
  int sampleCount() const { return static_cast<int>(poses_.size()); }
  // Length of the path the foot's toe travels in the body frame (floor plane) from phase p0 to p1
  // (seconds, p1 >= p0, may span cycles): the spatial distances d_s, d_e of Figure 6.4.
  float toePath(int foot, float p0, float p1) const;

 private:
  float wrap(float phase) const;
  static void smoothFeet(WalkCycle& c, int halfWidth);  // halfWidth in samples
  Skeleton skeleton_;
  std::vector<Pose> poses_;
  std::vector<FootFrame> feet_[2];
  std::vector<float> cum_[2];  // per foot: toe path length from phase 0 to each sample, then the total
  float dt_ = 1.0f / 120.0f, period_ = 1.0f, second_ = 0.5f, leg_ = 0.86f, floor_ = -0.97f;
  float stride_ = 0.0f, clipSpeed_ = 0.0f;
  float peak_[2] = {0.5f, 0.5f};
  int first_ = 0;
  PlanarFrame step_[2];
};

}  // namespace gp
