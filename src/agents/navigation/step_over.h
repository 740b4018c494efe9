#pragma once
// Stepping over an obstacle (thesis 6.4). Two parts, both pure (no comms, no randomness of their
// own) so the navigation agent can drive them and tests can run them on a bare WalkGenerator:
//  * decideStepOver (6.4.1): the obstacle affords stepping over when its height over the actor's leg
//    length is below the actor's maximum step height (20-50 %, default 40 %) and its depth along the
//    path over leg length below a second threshold; then the actor steps over with probability
//    step-over tendency x the object's step_over feature. The caller supplies the uniform draw
//    from the kernel's keyed generator, so the decision is reproducible.
//  * StepOverPlanner (6.4.2): plans the steps around the crossing and drives the walk generator
//    through WalkTransforms. Footfalls are placed by transform extent (step length); the crossing
//    steps get transform extent for height and shift peak so the clip's own lift peaks as the foot
//    passes the obstacle. The planning is done while the lead foot takes its previous step (two
//    steps ahead, as Patla et al. found), and placement follows the thesis's rule: the difference
//    between the obstacle's TTC and the TTC of where the foot comes to rest, in normal step times,
//    scales the next step.
//
// Crossing geometry (all along the walking direction, "foot centre" = the midpoint of heel and toe
// tip on the sole): the lead foot's centre passes over the obstacle's centre `leadCross` of the way
// through its stride (lift-off to landing), the trail foot's `trailCross` of the way. With a stride
// S for both feet this fixes the four footfalls round the obstacle:
//   lead take-off  xc - leadCross*S,   trail take-off  xc - trailCross*S,
//   lead landing   xc + (1-leadCross)*S, trail landing xc + (1-trailCross)*S.
// S is two normal steps, lengthened (up to `maxStrideSteps` normal steps) until the lead's heel
// lands `landingGap` beyond the far face; if it cannot, the lead fraction gives way (it stays the
// largest that leaves the gap). Steps before the take-off are regulated (each within +-30 %) so
// that the lead foot comes to rest at its take-off point.
//
// Height: a walking clip lifts its swing foot only 4-11 cm and often dips in mid-swing, so transform
// extent for height (the clip's sole curve times a factor, at most 5 in WalkTransforms) cannot put
// a foot 35 cm (lead) or 70 cm (trail) above the floor over a whole 15 cm deep box. The planner
// therefore also raises the crossing foot in the output frame (liftSwingFoot, two-bone IK on that
// leg) wherever the clip's foot is lower than the clearance profile: the obstacle's top plus the
// clearance while any part of the foot is over the obstacle (plus `overhang` either side); before
// that it rises with smoothstep over the time (and the distance) from lift-off to reaching the
// obstacle, after it comes down over the time left to the landing, so the foot neither jumps nor
// comes down on the obstacle.
//
// Use from the navigation agent, per actor:
//   1. on a frontal collision with obstacle o:  d = decideStepOver(StepObstacle::fromObject(o),
//      heading, legLength, params, stream.uniform());  if d.stepOver: planner.begin(obstacle, gen)
//      (else walk around it). Without the feature "step_over" the object's feature is 0.
//   2. every frame:  gen.advance(dt, frame);  u = planner.update(gen, frame, dt, wanted);  where
//      `wanted` is what nav would otherwise set (speed-ups); while active, don't setTransforms.
//   3. events (u.events): Planned -> immediate + monitor gaze requests for o (6.4.3);
//      LeadCrossing -> purge requests for o; Done -> back to normal; Aborted -> too late to step
//      over: walk around or stop (never ignore it). u.phase is the state to show/dump.
#include <string>
#include <vector>

#include "agents/walking/walk_generator.h"

namespace gp {

class PhysicalObject;

struct StepOverParams {
  float maxStepHeight = 0.4f;    // highest obstacle, fraction of leg length, 0.2..0.5, default 0.4
  float maxStepWidth = 0.5f;     // deepest obstacle along the path, fraction of leg length, 0..2, default 0.5
  float tendency = 0.9f;         // the actor's step-over tendency, 0..1, default 0.9
  float leadClearance = 0.15f;   // m, lead sole above the obstacle's top, 0..1, default 0.15
  float trailClearance = 0.5f;   // m, trail sole above the obstacle's top, 0..1, default 0.5
  float leadCross = 0.8f;        // fraction of the lead stride at which it crosses, 0.05..0.95, default 0.8
  float trailCross = 0.35f;      // fraction of the trail stride at which it crosses, 0.05..0.95, default 0.35
  float landingGap = 0.15f;      // m, lead heel beyond the far face at landing, 0..0.5, default 0.15
  float overhang = 0.03f;        // m, the clearance holds this far either side of the obstacle, 0..0.2, default 0.03
  float maxStrideSteps = 2.6f;   // longest crossing stride in normal step lengths, 2..3.5, default 2.6
  StepOverParams clamped() const;  // ranges applied; non-finite values become the defaults
};

// An obstacle as a box standing on the floor (world frame).
struct StepObstacle {
  glm::vec2 centre{0.0f};       // m, floor (x, z) of the box's centre
  glm::vec2 halfSize{0.1f};     // m, half extents along the box's own x and z, > 0
  float yaw = 0.0f;             // radians about +y (the box's x axis is (cos yaw, 0, -sin yaw))
  float height = 0.1f;          // m, the box's top above the floor, > 0
  float stepOverFeature = 1.0f; // the object's step_over feature, 0..1 (absent = 0)
  // The object's bounding box at the current frame and its step_over feature (0 when absent).
  static StepObstacle fromObject(const PhysicalObject& o);
  // Near and far faces along the unit floor direction `dir`, measured from `origin` (m).
  void span(glm::vec2 origin, glm::vec2 dir, float& nearX, float& farX) const;
};

struct StepOverDecision {
  bool affords = false;       // height and depth below the thresholds
  bool stepOver = false;      // affords and the random draw fell below the probability
  float heightRatio = 0.0f;   // height / leg length
  float widthRatio = 0.0f;    // depth along `dir` / leg length
  float probability = 0.0f;   // tendency x feature
  std::string reason;         // "step over", "too high", "too wide", "declined"
};

// 6.4.1. `dir`: the walking direction (floor, need not be unit); `legLength` m (> 0); `draw` uniform
// in [0, 1) from the kernel's keyed generator.
StepOverDecision decideStepOver(const StepObstacle& o, glm::vec2 dir, float legLength, const StepOverParams& p,
                                double draw);

// The mannequin's sole as five points (heel, heel-ball, ball, ball-tip, tip) in the frame of `world`
// (forwardKinematics output): the shape of the body mesh's shoe, scaled by leg length.
void footSolePoints(const Skeleton& s, const std::vector<RigidTransform>& world, int foot, glm::vec3 out[5]);

enum class StepOverPhase { Idle, Approaching, Planned, Crossing, Done, Aborted };
const char* phaseName(StepOverPhase p);  // "idle", "approaching", "planned", "crossing", "done", "aborted"

struct StepOverEvent {
  enum Kind { Planned, LeadCrossing, TrailCrossing, Done, Aborted };
  Kind kind = Planned;
  int foot = -1;              // Planned: the lead foot; crossings: the crossing foot
  float ttcDifference = 0;    // Planned: (TTC of the obstacle's near face - TTC of the lead's resting ball)
                              // / normal step time
  std::string detail;         // Aborted: why
};
const char* eventName(StepOverEvent::Kind k);  // "step_over_planned", "step_over_lead", ...

struct StepOverUpdate {
  StepOverPhase phase = StepOverPhase::Idle;
  std::vector<StepOverEvent> events;  // what happened in this call
  WalkTransforms transforms;          // what was set on the generator
  bool lifted = false;                // the frame's swing foot was raised
};

// Plain data only (no strings, vectors or pointers): the navigation agent snapshots it by memcpy
// with its keyframed state, and static_asserts that it stays trivially copyable.
class StepOverPlanner {
 public:
  explicit StepOverPlanner(StepOverParams p = {});
  const StepOverParams& params() const { return p_; }

  // Starts handling `o` with the generator walking towards it (any point of the current step).
  // The walking direction is the body's heading now.
  void begin(const StepObstacle& o, const WalkGenerator& g);
  void cancel();  // back to Idle; the next update restores `base`
  StepOverPhase phase() const { return phase_; }
  bool active() const { return phase_ == StepOverPhase::Approaching || phase_ == StepOverPhase::Planned ||
                               phase_ == StepOverPhase::Crossing; }
  int leadFoot() const { return lead_; }

  // Call right after every g.advance(dt, frame), with the same dt (s). While active it sets the
  // generator's transforms (base with extent length, extent height and peak replaced;
  // base.speedModifier passes through), re-evaluates the frame when a landing changed them and
  // raises the crossing foot in `frame`. While active, pass the transforms you want as `base`
  // rather than calling setTransforms.
  StepOverUpdate update(WalkGenerator& g, WalkFrame& frame, float dt, const WalkTransforms& base = {});

 private:
  struct Plan {
    float stride = 0, leadFrac = 0;
    float leadOff = 0, trailOff = 0, leadLand = 0, trailLand = 0;  // ball x of the four footfalls
  };
  float x(glm::vec2 p) const { return glm::dot(p - origin_, dir_); }
  Plan ideal(float sn, float k) const;
  bool fromTakeOff(float lb, float sn, float k, Plan& pl, std::string& why) const;
  float peakFraction(const WalkCycle& c, int foot, float spatial) const;
  void startCrossing(const WalkGenerator& g, int foot, float from, float to, float clearance, float dt);
  void stepStart(const WalkGenerator& g, StepOverUpdate& u, float dt);
  void applyLift(const WalkGenerator& g, WalkFrame& f, StepOverUpdate& u);

  StepOverParams p_;
  StepObstacle obstacle_;
  StepOverPhase phase_ = StepOverPhase::Idle;
  glm::vec2 origin_{0.0f}, dir_{0.0f, 1.0f};
  float near_ = 0, far_ = 0, top_ = 0;
  int lead_ = -1, stage_ = 0;  // stage: 0 approach, 1 lead to take-off, 2 trail placement, 3 lead crossing, 4 trail crossing
  Plan plan_;
  float extent_ = -1.0f, height_ = 1.0f, peak_ = -1.0f;  // extent < 0: base's
  int crossingFoot_ = -1;
  float clearance_ = 0;
  float swingFrom_ = 0, swingTo_ = 0;  // centre x of the crossing foot at lift-off and landing
  float swingTime_ = 0;                // s of cycle time into the crossing step
  float uBand_ = 0.5f, uExit_ = -1.0f; // swing fractions: reaching the obstacle (predicted), leaving it
  float leadAt_ = 0, trailAt_ = 0, leadLandAt_ = 0;  // ball x where the feet actually came to rest
  bool pendingRestore_ = false, begun_ = false;
};

}  // namespace gp
