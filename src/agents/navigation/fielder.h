#pragma once
// The LOT fielder on the mannequin (thesis 3.5.2, Figures 3.13-3.17): the Linear Optical
// Trajectory strategy (world/vision/ball_catching.h) decides where the fielder should be, and the
// walk generator takes it there one footstep at a time along its curve. At every footfall (and
// when the strategy starts) the destination is put on the line of the strategy's desired velocity
// and the walk is sped up or slowed down to that speed: speed modifier and transform extent
// together (quicker and longer steps), held to the actor's maximum speed. The eye is the
// mannequin's own (the midpoint of its eye joints in the walking pose), so what is measured is
// what a viewer would see. Pure: no comms, no randomness; the caller feeds the ball each frame.
#include <memory>
#include <optional>

#include "agents/walking/walk_generator.h"
#include "world/vision/ball_catching.h"

namespace gp {

struct FielderParams {
  vision::LotParams lot;          // look-ahead of the strategy (default 0.5 s)
  float maxSpeed = 0.0f;          // m/s, the fastest the actor walks or runs, 0 = the walk's limit
                                  // (speed modifier 3 x transform extent 2 x the clip's speed)
  float standSpeed = 0.15f;       // m/s, below this desired speed the actor stops, 0..1, default 0.15
  float destinationAhead = 3.0f;  // normal steps, how far along the desired direction the destination
                                  // is put (so the curve does not end within a step), 2..10, default 3
};

class MannequinFielder {
 public:
  // Stands the actor at `start` (floor frame). Throws gp::Error on a null cycle.
  MannequinFielder(std::shared_ptr<const WalkCycle> cycle, const PlanarFrame& start, FielderParams p = {});

  // Advances one frame of dt seconds with the ball as the eye sees it now; writes the walk frame.
  void advance(const vision::BallObservation& ball, float dt, WalkFrame& out);

  glm::vec3 eye() const { return eye_; }      // m, world, after the last advance
  float eyeHeight() const { return eyeHeight_; }  // m, standing, used by the strategy
  bool engaged() const { return lot_.engaged(); }
  float speedLimit() const;                    // m/s, the fastest this actor goes
  const WalkGenerator& generator() const { return gen_; }
  float requestedSpeed() const { return requested_; }  // m/s, the strategy's speed after the limit

 private:
  void steer(const glm::vec3& desiredVelocity);
  WalkGenerator gen_;
  FielderParams p_;
  vision::LotFielder lot_;
  float eyeHeight_ = 1.6f;
  glm::vec3 eye_{0.0f};
  glm::vec2 lastPos_{0.0f}, vel_{0.0f};
  float requested_ = 0.0f;
  int lastLanded_ = -1;
  bool first_ = true;
};

// One footstep's steering of a fielder (shared by MannequinFielder and the navigation agent's
// fielding, navigation_agent.h): the desired ground velocity (x, z; m/s) is held to `speedLimit`;
// below p.standSpeed the path is cleared (the actor stops at its next footfall); else the
// transforms are set for that speed (speed modifier and transform extent together) and the only
// destination is put ahead along it. Returns the speed asked for after the limit (m/s).
float steerFielder(WalkGenerator& g, glm::vec2 desiredVelocity, float speedLimit, const FielderParams& p);
// The fastest a fielder walks or runs on this cycle (m/s): p.maxSpeed when set, at most speed
// modifier 3 x transform extent 2 x the clip's speed.
float fielderSpeedLimit(const WalkCycle& c, const FielderParams& p);
// The mannequin's standing eye height on this cycle (m above the floor).
float fielderEyeHeight(const std::shared_ptr<const WalkCycle>& c);

// One launch played out on the mannequin: the ball flown with stepProjectile, the fielder advanced
// at `dt`, the outcome judged like vision::simulateCatch (caught when the eye is within
// `catchRadius` of the ball as it comes down through the eye's height).
struct MannequinCatchResult {
  vision::CatchOutcome outcome = vision::CatchOutcome::Missed;
  bool caught() const { return outcome == vision::CatchOutcome::Caught; }
  float closestApproach = 0.0f;  // m, eye to ball as the ball falls through eye height
  float crossingTime = 0.0f;     // s after launch
  float requiredSpeed = 0.0f;    // m/s, start to crossing point over the time from launch
  float peakSpeed = 0.0f;        // m/s, fastest frame-to-frame speed of the body
  int frames = 0;
};
MannequinCatchResult simulateMannequinCatch(std::shared_ptr<const WalkCycle> cycle, const vision::Launch& launch,
                                            const PlanarFrame& start, const FielderParams& p = {},
                                            float catchRadius = 0.5f, float dt = 1.0f / 60.0f, float maxTime = 20.0f);

}  // namespace gp
