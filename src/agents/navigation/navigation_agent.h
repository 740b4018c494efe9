#pragma once
// NavigationAgent (Phase::Behaviour): one per actor. Walks the actor with a WalkGenerator through
// its scene destinations (ActorDesc.destinations) and the walk requests other agents send, and runs
// the reactive hierarchy of thesis 6.2.2-6.3 over it, led by attention (6.3):
//  * path vision (the second peripheral vision agent of Figure 6.7): an obstacle entering the
//    corridor ahead of a walking actor is sent to the attention manager - immediate when its TTC
//    is below attention.immediate_ttc, else a monitor request with probability
//    attention.peripheral_monitor_probability (4.4.6) - and joins the aware list; one in the
//    corridor near the centre of the gaze captures attention (an immediate glance), and so does,
//    failing that, the nearest still one close ahead (TTC under attention.immediate_ttc) never
//    looked at that lies beyond the periphery of a gaze turned away from the path;
//  * collision detection only for the object the actor FIXATES (gaze.focus_object): the bearing
//    at the fixation's start and now go to the constant-angle test (world/vision/
//    collision_detector.h); a collision with positive TTC, confirmed by the two motions' miss
//    distance being under the body's radius plus the obstacle's half-width, is reported
//    (`collision_predicted`, value = TTC) and passed on to the walking agents below;
//    A fixated still object the walked curve runs into is a collision too (6.3.1 footnote 2: the
//    angle test is not needed for what lies on the path, and it misjudges while the actor turns);
//  * an object of the aware list in the path with TTC under walking.imminent_ttc, seen in the
//    periphery now, goes straight to them (`imminent_in_path`, 6.3.1 footnote 2) - a still one
//    only on the frame it comes into the path ahead (seen earlier, it had its chance of a look);
//    a moving one in the periphery that will come within reach of the body within
//    attention.immediate_ttc (a car crossing the path enters the corridor only as it arrives) gets
//    an immediate look;
//  * with walking.attention_gating false every avoid object within the perception radius is tested
//    every frame instead (the bearing change extrapolated over a 0.3 s virtual fixation);
//  * frontal collisions: walk around (`walk_around`): control points beside the obstacle where the
//    actor meets it, on the side obstacle_avoidance.h chooses (ties random with walking.right_bias,
//    from this agent's keyed stream "side"). A frontal MOVING obstacle too close to get round
//    (meeting within one step) makes the actor stop until it has passed (`stop_for`);
//  * side-on collisions: TTC above walking.safe_ttc, and the actor can cross the obstacle's path at
//    the raised speed before its front arrives: speed modifier and transform extent raised
//    (`speed_up_for`) until the obstacle has passed; else carry on (looking at it again once its
//    last report is 1 s old) until TTC falls below walking.stop_ttc, then stop (`stop_for`, on a
//    judgement at most 2.5 s old) and start again (`resume`) when the obstacle has
//    crossed the path or its TTC is negative. An obstacle that stands still while the actor stands
//    stopped for it (two walkers stopped for each other never see the other pass) is decided by
//    priority (obstacle_avoidance.h goesFirst: the one nearer the crossing of their facing lines
//    goes, a tie to the lower object index); the other waits for it to pass, or kYieldWait at most;
//  * impatience (beyond the thesis; a crowd's jam, issue 11): an actor that has stood stopped for
//    an obstacle longer than its patience (kPatience plus a keyed per-stop jitter) while that
//    obstacle is not about to clear its path looks for a gap: of a few headings round the way on,
//    the one whose straight walk stays clear longest of every body it is aware of (the aware list;
//    with gating off, every body nearby) and of the planner's walls, and walks a short way along it
//    before taking up its route again (seekGap);
//  * crowd steering (beyond the thesis; walking.crowd_steering, off by default): with three or more
//    bodies it is aware of within kCrowdGap of its own, the actor stops judging obstacles one at a
//    time - its threats are dropped and their requests purged - and every kCrowdInterval chooses a
//    heading, or to stand, against all of them at once (crowd_steering.h), walking towards a point
//    kCrowdAhead along it before its way on (re-planned from where it is when the planner is on);
//    after kCrowdCalm with at most one such body it takes up its route and the rules above again;
//  * gaze while navigating (6.4.3): a monitor request for an obstacle when it is first passed on
//    (minimum distance 0.5 m, so the look ends as it is passed), an immediate gaze when stopping for
//    it, a purge of its requests as the crossing of a step over starts (and a gaze ahead along the
//    path while the feet cross, so no look at it goes on) and when it has been passed.
//  * fielding (3.5.2, fielder.h): an actor whose own feature `field` is > 0 fields the nearest
//    moving object whose `field` feature (as it sees it) is > 0: while the ball is above its eyes
//    the LOT strategy steers its walk one footstep at a time (destination and speed at each
//    footfall); the gaze is asked to track the ball (an immediate look when it is launched, then a
//    monitor request renewing it every frame) until it comes down through eye height, when the
//    actor stops and the requests are purged.
// Step over (6.4, step_over.h) is tried first for a frontal obstacle; with walking.planner on, the
// global planner (global_planner.h, Recast/Detour over the static geometry at frame 0) inserts
// intermediate destinations between the route's points.
//
// Comms (bundle actors.<id>.walk): `request` transient WalkRequest (walk_request.h); `place`
// transient vec3 (world; y ignored): the body is put there at once and stands, its path and
// everything it was avoiding dropped (a scripted placement: the SteerSuite runner takes a finished
// actor out of the others' way with it, as SteerSim removes it); `walking`,
// `arrived` bool; `planted` int (0 left, 1 right); `stopped_for`, `speeding_for`, `stepping_over`
// int (object index or -1; stepping_over from the planning of a step over to its end, so the bump
// detector judges that object by the feet rather than the body cylinder); `destination` vec3 (the
// next point it walks to; its position when none).
// actors.<id>.motion.walk: the PoseLayer (pose_layer.h), weight 1 while it drives the body.
// While active (from its first destination on) it holds the body object's position and
// orientation (the floor point under the pelvis and the heading) and the actor's `state`
// ("walking" / "standing"). A key the animator sets on the body takes it back: the walk restarts
// from there. All private state is in saveState/loadState.
#include <memory>
#include <vector>

#include "agents/agent.h"
#include "agents/attention/attention_manager.h"
#include "agents/attention/attention_request.h"
#include "agents/body/pose_layer.h"
#include "agents/navigation/crowd_steering.h"
#include "agents/navigation/fielder.h"
#include "agents/navigation/global_planner.h"
#include "agents/navigation/step_over.h"
#include "agents/navigation/walk_request.h"
#include "agents/scene/actor.h"
#include "agents/walking/walk_generator.h"
#include "world/event.h"
#include "world/scene_file.h"
#include "world/world.h"

namespace gp {

class Timeline;

class NavigationAgent final : public Agent {
 public:
  // Loads the actor's walking clip (shared per file). Throws gp::Error naming the actor and `walk`.
  NavigationAgent(Actor& actor, World& world, EventLog& log, const SceneDescription& scene, const ActorDesc& desc);

  Phase phase() const override { return Phase::Behaviour; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;
  void paramChanged(CommBase& comm) override;
  void saveState(StateWriter& w) const override;
  void loadState(StateReader& r) override;

  const WalkGenerator& walker() const { return walker_; }
  Comm<WalkRequest>& request() const { return request_; }

  // An obstacle passed on to the walking agents (private state; no implicit padding).
  struct Threat {
    float ttc = 0;          // s, last computed
    float since = 0;        // s, scene time it was passed on
    int32_t object = -1;
    int32_t kind = 0;       // 0 frontal, 1 side-on
    int32_t action = 0;     // 0 carry on, 1 walk around, 2 speed up, 3 stop, 4 step over
    int32_t side = 0;       // +1 left, -1 right, 0 not chosen
    int32_t imminent = 0;   // came by the imminent-in-path route
    int32_t announced = 0;  // bit 0 walk_around, 1 speed_up_for, 2 stop_for reported
    float reported = 0;     // s, scene time of its last collision_predicted event
    int32_t stepping = 0;   // step over (6.4.1): 0 not decided, 1 stepping over, 2 not (walk round)
    float still = -1;       // s, scene time since which it has stood still while the actor stood stopped for it (-1 not)
  };
  // The fixation the collision detector is timing (private state).
  struct Fixation {
    float start = 0;        // s
    float headingDeg = 0;
    glm::vec3 eye{0.0f}, velocity{0.0f};
    glm::vec3 objPosition{0.0f}, objVelocity{0.0f};
    glm::quat objOrientation{1, 0, 0, 0};
    int32_t object = -1;
  };
  const std::vector<Threat>& threats() const { return threats_; }

 private:
  struct Params {
    double speedModifier, safeTtc, stopTtc, imminentTtc, speedUpModifier, speedUpExtent, clearance, angleTol,
        rightBias, maxSpeed, immediateTtc, monitorProbability, radius;
    float bodyRadius;  // m, walking.body_radius
    bool gating;
    bool crowd;        // walking.crowd_steering
  };
  Params params() const;
  PlanarFrame keyedStart() const;
  void activate();
  void applyRequest(const WalkRequest& r, const FrameContext& ctx);
  void syncRoute();
  void setRoute(const std::vector<glm::vec2>& pts, const std::vector<int32_t>& owners);
  void clearDetours(int32_t object);
  glm::vec2 heading() const;
  float walkSpeed() const;
  void pathVision(const Params& p, const FrameContext& ctx);
  void detectCollisions(const Params& p, const FrameContext& ctx);
  void imminentInPath(const Params& p, const FrameContext& ctx);
  Threat* findThreat(int32_t object);
  bool plannedAround(const PhysicalObject& o) const;
  void passOn(int32_t object, float ttc, bool imminent, const Params& p, const FrameContext& ctx);
  void decide(Threat& t, const Params& p, const FrameContext& ctx);
  bool canPassInFront(const PhysicalObject& o, const Params& p) const;
  void walkAround(Threat& t, const Params& p);
  bool tryStepOver(Threat& t, const Params& p);
  StepOverParams stepParams() const;
  StepOverPlanner& stepper() { return *reinterpret_cast<StepOverPlanner*>(stepBuf_); }
  const StepOverPlanner& stepper() const { return *reinterpret_cast<const StepOverPlanner*>(stepBuf_); }
  void newStepper();
  void planRoute();  // intermediate destinations from the global planner, when it is on
  std::shared_ptr<const GlobalPlanner> buildPlanner(const Params& p) const;
  void replanAfterDetour();
  void stopFor(Threat& t);
  void resumeWalk();
  void updateThreats(const Params& p, const FrameContext& ctx);
  bool passed(const Threat& t, const Params& p) const;
  bool resumeFirst(Threat& t, const PhysicalObject& o, const FrameContext& ctx);
  void seekGap(const Params& p, const FrameContext& ctx);
  bool crowdSteer(const Params& p, const FrameContext& ctx);
  void gatherCrowd(const Params& p, float range);
  int crowdCount(const Params& p) const;
  void crowdWayOn(std::vector<glm::vec2>& pts, std::vector<int32_t>& own) const;
  void planWayOn(const std::vector<glm::vec2>& d, const std::vector<int32_t>& o, std::vector<glm::vec2>& pts,
                 std::vector<int32_t>& own) const;
  void knownBodies(const Params& p, glm::vec2 at, float range);
  float plainWalkSpeed(const Params& p) const;
  void dropAvoidance();
  void dropCrowd();
  void clearCrowdStop();
  void enterCrowd(const FrameContext& ctx);
  void leaveCrowd();
  float clearsPathIn(const PhysicalObject& o, const Params& p) const;
  void event(EventType type, int32_t object, double value = NAN);
  void sendRequest(AttentionRequest::Kind kind, int32_t object, bool glance);
  void publish(const WalkFrame& f, const FrameContext& ctx);
  void field(const FrameContext& ctx, bool stepStart);
  void lookAheadWhileCrossing();

  // Fielding (private state), kept in zeroed storage like the step-over planner: the LOT
  // strategy's object has padding bytes, and it is snapshot by memcpy.
  struct Fielding {
    vision::LotFielder lot;
    glm::vec3 lastBallVelocity{0.0f};
    glm::vec3 lastEye{0.0f};
    glm::vec3 lastBall{0.0f};
    glm::vec2 lastPos{0.0f}, velocity{0.0f};
    int32_t ball = -1;
    int32_t phase = 0;  // 0 waiting for a launch, 1 tracking, 2 done
  };

  Actor& actor_;
  World& world_;
  EventLog& log_;
  std::shared_ptr<const WalkCycle> cycle_;
  std::vector<glm::vec2> sceneRoute_;  // the scene's destinations (floor x, z)
  float groundY_ = 0;
  RequestChannel attention_;
  Comm<WalkRequest>& request_;
  Comm<glm::vec3>& placeComm_;
  Comm<bool>& walkingComm_;
  Comm<bool>& arrivedComm_;
  Comm<int>& plantedComm_;
  Comm<int>& stoppedForComm_;
  Comm<int>& speedingForComm_;
  Comm<int>& steppingOverComm_;
  Comm<glm::vec3>& destinationComm_;
  Comm<PoseLayer>& layer_;
  std::vector<const CommBase*> walkingParams_;
  const Comm<double>* immediateTtc_;
  const Comm<double>* radius_;
  const Comm<double>* monitorProbability_;
  std::vector<uint32_t> corridor_;  // path vision's scratch: the objects along the path this frame
  GazeSource gaze_{actor_};  // the eyes and gaze direction, found again at reset (read many times a frame)
  const Comm<int>* focusKind_ = nullptr;
  const Comm<int>* focusObject_ = nullptr;
  const Comm<int>* lookSource_ = nullptr;
  const Comm<std::vector<int32_t>>* aware_ = nullptr;

  // Private state (snapshot).
  WalkGenerator walker_;
  std::vector<int32_t> owners_;          // per walker destination: -1 a route point, -2 the planner's, else the obstacle of a detour
  std::vector<glm::vec2> savedRoute_;    // the route while stopped
  std::vector<int32_t> savedOwners_;
  std::vector<WalkRequest> requests_;    // received since the last frame
  std::vector<glm::vec3> places_;        // `place` writes received since the last frame
  std::vector<Threat> threats_;
  std::vector<int32_t> inPath_;          // sorted: obstacles in the corridor ahead last frame
  struct Captured {
    float time;      // s, scene time of the last look at it
    int32_t object;
  };
  std::vector<Captured> captured_;       // sorted by object: those of them looked at, and when
  Fixation fix_;
  float layerWeight_ = 0;
  float faceYaw_ = 0;                    // rad
  int32_t active_ = 0, face_ = 0, arrived_ = 0, wasWalking_ = 0, stoppedFor_ = -1, speedingFor_ = -1;
  int32_t steppingOver_ = -1;            // the obstacle being stepped over, or -1
  int32_t lastLanded_ = -1;              // the foot that landed last frame, or -1
  float stoppedAt_ = -1;                 // s, scene time the actor stopped for stoppedFor_ (-1 not stopped)
  float patience_ = 0;                   // s, how long it waits there before looking for a gap (seekGap)
  float shuffleUntil_ = -1;              // s, walking to a gap: no stop for another obstacle until then
  int32_t crowd_ = 0;                    // 1 while crowd steering (walking.crowd_steering)
  int32_t crowdStopped_ = 0;             // crowd steering stands: no heading scored better
  float crowdNext_ = 0;                  // s, scene time of the next heading choice
  float crowdCalm_ = -1;                 // s, since when the vicinity has not been a crowd (-1: it is)
  std::vector<glm::vec2> crowdRoute_;    // the way on while crowd steering stands
  std::vector<int32_t> crowdOwners_;
  // Scratch for the crowd's heading choice (not state: filled afresh for each choice).
  std::vector<CrowdNeighbour> crowdNear_;
  std::vector<Footprint> crowdBoxes_;
  std::vector<glm::vec2> crowdBoxVel_;
  alignas(Fielding) unsigned char fieldBuf_[sizeof(Fielding)] = {};
  Fielding& fielding() { return *reinterpret_cast<Fielding*>(fieldBuf_); }
  // The step-over planner (step_over.h), kept in zeroed storage and snapshot by memcpy: it is
  // trivially copyable and never assigned, so its padding bytes stay deterministic.
  alignas(StepOverPlanner) unsigned char stepBuf_[sizeof(StepOverPlanner)] = {};
  std::string stateText_;                // what `state` was last set to
  // Scratch (not state).
  std::vector<uint32_t> scratch_;
  std::vector<int32_t> entered_;         // sorted: obstacles that came into the corridor this frame
  // The global planner over the static geometry, built when frame 0 is computed with
  // walking.planner on (derived from the scene, not state).
  std::shared_ptr<const GlobalPlanner> planner_;
  // Fielding (derived from the scene): the actor fields, its standing eye height (m).
  bool fields_ = false;
  float eyeHeight_ = 1.6f;
};

// Adds the navigation agent of `actor` (the call Simulation makes for each actor, before its
// mannequin agent so the mannequin shows this frame's step).
NavigationAgent& addNavigationAgent(Timeline& timeline, Actor& actor, World& world, EventLog& log,
                                    const SceneDescription& scene, const ActorDesc& desc);

}  // namespace gp
