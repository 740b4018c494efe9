#pragma once
// The walk generator (thesis 6.2.1): plays a straightened walk cycle along a Kochanek-Bartels
// curve through the actor's destinations.
//  * Ground: the planted foot stays still in the world; its change relative to the body (after
//    the warps below) becomes the actor's motion, so the actor moves and turns.
//  * Curve following: at the start of each step the step planner places the next footfall on the
//    curve one (extent-scaled) normal step length on, parallel to the curve, the body centred on
//    it. The step is warped so the foot lands there: diff = (footfall - current) - (end - start),
//    half added to the moving foot and half subtracted from the planted one (Figure 6.5), blended
//    out of the old diff while d_s < d_e and into the new one after (Figure 6.4), on the foot's
//    floor position and yaw. The legs reach the warped feet by two-bone IK.
//  * Destinations may be added, moved and removed while walking: the curve is rebuilt from the
//    footfall being stepped to (its direction kept) through the remaining destinations.
//  * Hand-over: at a footfall the body passes from the old planted foot to the new one at the same
//    place, but its velocity changes by the difference of the two feet's motions (captured feet
//    slide against each other in double support). That change is spread over `handOver` cycle
//    seconds after the footfall: the body goes on at the old foot's velocity and eases into the
//    new foot's, so it does not jump between frames.
//  * Arrival: when the curve's end is nearer than a step, the step goes to the end and the actor
//    stops there (both feet down); a new destination starts it again.
// All state is in save()/load(); nothing is random; every output is finite.
#include <memory>
#include <vector>

#include "agents/walking/kochanek_bartels.h"
#include "agents/walking/step_planner.h"
#include "agents/walking/walk_cycle.h"
#include "agents/walking/walk_transforms.h"
#include "comms/state_io.h"
#include "mannequin/ik.h"

namespace gp {

struct WalkGeneratorParams {
  KochanekBartelsParams spline;  // tension, continuity, bias of the path (defaults 0)
  StepPlannerParams planner;     // Newton tolerance and iterations
  float handOver = 0.08f;        // cycle seconds after a footfall over which the body eases from the old planted
                                 // foot's velocity into the new one's; 0..0.2, default 0.08 (at most a quarter step)
};

struct WalkFrame {
  RigidTransform root;       // the actor's global root transform (the floor at world y = 0)
  Pose pose;                 // the mannequin pose in the root frame
  int planted = 0;           // 0 left, 1 right
  int landed = -1;           // the foot that landed during this advance, or -1
  bool walking = false;
};

class WalkGenerator {
 public:
  WalkGenerator(std::shared_ptr<const WalkCycle> cycle, WalkGeneratorParams p = {});
  const WalkCycle& cycle() const { return *cycle_; }

  // Stands the actor with its body at `body` (floor position and heading), feet as at the cycle's
  // first footfall, no destinations.
  void start(const PlanarFrame& body);
  // Destinations still ahead (metres, floor x/z). Edits throw gp::Error on a non-finite point or
  // a bad index and then change nothing.
  const std::vector<glm::vec2>& destinations() const { return pending_; }
  void addDestination(glm::vec2 p, int index = -1);  // -1 = at the end
  void moveDestination(int index, glm::vec2 p);
  void removeDestination(int index);

  void setTransforms(const WalkTransforms& t) { transforms_ = t.clamped(); }
  const WalkTransforms& transforms() const { return transforms_; }

  // Advances `dt` seconds (>= 0) and writes the frame.
  void advance(float dt, WalkFrame& out);
  // The frame at the current state without advancing.
  void frame(WalkFrame& out) const;

  bool walking() const { return walking_ != 0; }
  const KochanekBartelsSpline& path() const { return spline_; }
  PlanarFrame plannedFootfall() const { return target_; }  // where the swinging foot will land
  PlanarFrame body() const;                                // the body's floor frame now
  int planted() const { return planted_; }

  void save(StateWriter& w) const;
  void load(StateReader& r);  // throws gp::Error on a blob that does not fit

 private:
  struct Offset {  // additive warp of a foot's floor frame (metres x/z, radians)
    glm::vec2 p{0.0f};
    float yaw = 0.0f;
  };
  void plan();
  void land();
  void rebuild();
  float phase() const;
  void weights(float el, float& wOld, float& wNew) const;  // el: cycle seconds into the step
  Offset offset(int foot, float el) const;
  Offset offset(int foot) const { return offset(foot, elapsed_); }
  Offset blend(int foot, float wOld, float wNew) const;
  PlanarFrame plantedBody(float el) const;  // the body the planted foot gives, el into the step
  PlanarFrame warped(int foot, float ph, const Offset& o) const;
  // The body's floor frame, with the hand-over's easing; `planted`: the one the planted foot gives.
  PlanarFrame bodyAt(const Offset o[2], PlanarFrame* planted = nullptr) const;

  std::shared_ptr<const WalkCycle> cycle_;
  WalkGeneratorParams params_;
  WalkTransforms transforms_;
  KochanekBartelsSpline spline_;
  std::vector<glm::vec2> pending_;
  int toeJoint_[2] = {-1, -1};
  TwoBoneChain legs_[2];
  std::vector<int> legJoints_;  // the legs' joints and their ancestors, parents first: the FK the IK needs
  // State.
  int32_t planted_ = 0, walking_ = 0, arriving_ = 0, passed_ = 0;
  float stepStart_ = 0.0f, duration_ = 0.5f, elapsed_ = 0.0f;  // cycle seconds
  float targetT_ = 1.0f;                                     // curve parameter of target_'s centre
  glm::vec2 centre_{0.0f};                                   // that centre (metres)
  float centreYaw_ = 0.0f;                                   // the curve's direction there
  PlanarFrame anchor_;                                       // the planted foot in the world
  PlanarFrame target_;                                       // the swinging foot's footfall
  glm::vec2 handV_{0.0f};                                    // body velocity change at the last footfall (m per cycle s)
  float handW_ = 0.0f;                                       // and yaw rate change (rad per cycle s)
  Offset start_[2], end_[2];                                 // per foot: old and new warps
};

}  // namespace gp
