#include "agents/navigation/navigation_agent.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <new>

#include "agents/attention/attention_manager.h"
#include "agents/navigation/obstacle_avoidance.h"
#include "agents/navigation/shared_walk_cycle.h"
#include "agents/timeline.h"
#include "comms/error.h"
#include "world/floor_plane.h"
#include "world/scene_params.h"
#include "world/vision/collision_detector.h"
#include "world/vision/periphery.h"

namespace gp {

static_assert(std::is_trivially_copyable_v<StepOverPlanner>, "the step-over planner is snapshot by memcpy");

namespace {

constexpr float kMinFixation = 0.2f;     // s: a fixation shorter than this is not judged
constexpr float kMaxFixation = 0.5f;     // s: a longer look is judged in fixations of this length
constexpr float kVirtualFixation = 0.3f; // s: the bearing interval when attention gating is off
constexpr float kFadeOut = 0.3f;         // s: the walk layer fades out after arriving
constexpr float kFadeIn = 0.2f;          // s: and in when walking starts
constexpr float kTurnRate = glm::radians(120.0f);  // rad/s, turning on the spot to face the end heading
constexpr float kCorridorMargin = 0.3f;  // m: the path corridor's margin beyond body and obstacle
constexpr float kMissMargin = 0.1f;      // m: an imminent miss closer than body + half-width + this is a collision
// A predicted miss closer than body + half-width + this fraction of walk_around_clearance is a
// collision: the actor wants the room it would leave walking round (its personal space).
constexpr float kPersonalSpace = 0.9f;
// People keep more room from other people than from things (proxemics): the clearance is scaled
// by this for a person obstacle, in the prediction and in the detour alike.
constexpr float kPersonClearance = 1.5f;
float clearanceFor(const PhysicalObject& o, double clearance) {
  return static_cast<float>(clearance) * (*o.person.ptr() ? kPersonClearance : 1.0f);
}
constexpr float kPathLookahead = 12.0f;  // m: path vision looks this far ahead at most
constexpr float kReportAgain = 1.0f;     // s: a collision confirmed again after this is reported again
// s: a side-on obstacle is stopped for on a collision judgement at most this old; with an older
// one the actor carries on while it looks again (updateThreats asks for the look after kReportAgain).
constexpr float kStaleJudgement = 2.5f;
constexpr double kMonitorInterval = 0.8; // s: between the looks at an obstacle passed on
constexpr double kMonitorMinDistance = 0.5;  // m: the looks end as the obstacle is passed
constexpr float kCrossingLookAhead = 2.5f;   // m: while stepping over, the gaze goes this far ahead on the path
// deg: an obstacle in the path whose nearest edge is within this angle of the gaze direction (in
// the floor plane) is in central vision and captures attention - roughly the useful field of view
// around the point of gaze (project constant; the thesis gives none).
constexpr float kCentralDeg = 10.0f;
// s: an obstacle still in the path and in central vision this long after the last look at it
// captures attention again (a judgement made from afar, or while turning, is renewed).
constexpr float kRecapture = 1.0f;
// s: stopped for an obstacle that stands still and has priority (goesFirst), the actor waits this
// long for it to go before starting again anyway (it may have stopped for good).
constexpr float kYieldWait = 3.0f;
// Impatience in a jam (seekGap; beyond the thesis - issue 11's crowds, where every actor stood
// stopped for another one that was itself stopped or detouring round a third, and the priority
// rule for two does not untie rings of many). Project constants (the thesis gives none):
// s, range 0.5..10, default 2: how long an actor stands stopped for an obstacle that is not about
// to clear its path before it looks for a gap (about a pedestrian's wait before sidestepping).
constexpr float kPatience = 2.0f;
// fraction, 0..1, default 0.5: each stop's patience is kPatience x (1 + this x u), u a keyed draw
// in [0, 1) (stream "patience"), so a ring of stopped actors does not move all on one frame.
constexpr float kPatienceJitter = 0.5f;
// s, default 1.5: an obstacle that will be out of the corridor within this (at its motion across
// the heading) is about to clear the path: waiting for it goes on (a car or trolley crossing).
constexpr float kClearsSoon = 1.5f;
// The gap: headings at these angles (deg) from the way on are tried, right before left on a tie
// (people keep right), each walked straight for kGapHorizon against the aware bodies' motions.
constexpr float kGapAngles[] = {0.0f, -30.0f, 30.0f, -60.0f, 60.0f, -90.0f, 90.0f};
constexpr float kGapHorizon = 3.0f;  // s
constexpr float kGapMinTime = 1.0f;  // s: a heading clear for less than this is no gap (it waits on)
constexpr float kGapLength = 2.0f;   // m: the gap point lies at most this far along the heading
constexpr float kGapRoom = 0.05f;    // m: beyond the two bodies' edges, the gap's walk keeps this room
// Crowd steering (crowd_steering.h; walking.crowd_steering). Project constants:
// m, 0.5..5, default 1.5: a body whose edge is within this of the actor's counts towards a crowd.
constexpr float kCrowdGap = 1.5f;
constexpr int kCrowdEnter = 3;         // bodies within kCrowdGap that make a crowd
constexpr int kCrowdLeave = 1;         // at most this many for kCrowdCalm: no longer a crowd
constexpr float kCrowdCalm = 1.0f;     // s
constexpr float kCrowdInterval = 0.25f;  // s, between heading choices (DetourCrowd's runner: 5 frames at 20 Hz)
constexpr float kCrowdAhead = 1.5f;    // s: the crowd point lies this far along the heading at the walk's speed (at least 1 m)

glm::quat yawQuat(float rad) { return glm::angleAxis(rad, glm::vec3(0, 1, 0)); }
float yawOfQuat(const glm::quat& q) {
  const glm::vec3 f = q * glm::vec3(0, 0, 1);
  return std::atan2(f.x, f.z);
}

template <class T>
const Comm<T>* findComm(const CommBundle* b, const char* name) {
  if (!b) return nullptr;
  CommBase* c = b->find(name);
  return c && c->type() == typeid(T) ? static_cast<const Comm<T>*>(c) : nullptr;
}

double num(const CommBase* c) {
  // type() is virtual: asked once, not once per candidate (params() reads a dozen every frame).
  const std::type_info& t = c->type();
  if (t == typeid(double)) return *static_cast<const Comm<double>*>(c)->ptr();
  if (t == typeid(int)) return *static_cast<const Comm<int>*>(c)->ptr();
  if (t == typeid(bool)) return *static_cast<const Comm<bool>*>(c)->ptr() ? 1.0 : 0.0;
  return 0.0;
}

Footprint objectFootprint(const PhysicalObject& o) {
  return gp::footprintOf(*o.position.ptr(), glm::normalize(*o.orientation.ptr()), *o.bboxMin.ptr(), *o.bboxMax.ptr());
}

vision::OrientedBox boxAt(glm::vec3 position, const glm::quat& q, const PhysicalObject& o) {
  const glm::vec3 lo = *o.bboxMin.ptr(), hi = *o.bboxMax.ptr();
  const glm::vec3 h = glm::max(0.5f * (hi - lo), glm::vec3(1e-3f));
  // The box's bottom centre in the world (the mesh's box need not be centred on the position).
  const glm::vec3 c = position + q * glm::vec3(0.5f * (lo.x + hi.x), lo.y, 0.5f * (lo.z + hi.z));
  return vision::OrientedBox{c, glm::normalize(q), h};
}

bool obstacle(const PhysicalObject& o) { return *o.avoid.ptr() || *o.person.ptr(); }

// How close the actor at `p` comes to the footprint `fp` if both keep their velocities (relative
// velocity v = obstacle's - actor's), over `horizon` seconds: the nearest distance to the
// rectangle (a wall beside the path is as far as its near face, not its centre) and when.
struct Sweep {
  float distance = 1e30f;
  float time = 0.0f;
};
Sweep sweep(const Footprint& fp, glm::vec2 p, glm::vec2 v, float horizon) {
  Sweep s;
  constexpr int kSamples = 24;
  // Footprint::distanceTo, with its rotation's sine and cosine taken once instead of per sample.
  const float c = std::cos(-fp.yaw), sn = std::sin(-fp.yaw);
  for (int i = 0; i <= kSamples; ++i) {
    const float t = horizon * static_cast<float>(i) / kSamples;
    const glm::vec2 q = p - v * t - fp.centre;
    const glm::vec2 l{q.x * c + q.y * sn, -q.x * sn + q.y * c};
    const float dx = std::max(std::fabs(l.x) - fp.halfSize.x, 0.0f), dz = std::max(std::fabs(l.y) - fp.halfSize.y, 0.0f);
    const float d = std::sqrt(dx * dx + dz * dz);
    if (d < s.distance) {
      s.distance = d;
      s.time = t;
    }
  }
  return s;
}
constexpr float kHorizon = 8.0f;  // s, how far ahead straight-line motions are extrapolated

// The velocity the walking agents use for an object. A walking person's body sways from side to
// side with every step (tenths of a m/s across its path), which over seconds of prediction is
// more than a body width; what an onlooker extrapolates is the motion along its facing.
glm::vec3 seenVelocity(const PhysicalObject& o) {
  const glm::vec3 v = *o.velocity.ptr();
  if (!*o.person.ptr()) return v;
  const glm::vec3 f = *o.orientation.ptr() * glm::vec3(0, 0, 1);
  const glm::vec3 fl(f.x, 0, f.z);
  const float l = glm::length(fl);
  if (l < 1e-5f) return v;
  const glm::vec3 u = fl / l;
  return u * glm::dot(v, u);
}

// The global planner keeps this much more than the body's radius from the static geometry (0.3 m
// for the default 0.2 m body, the planner's own default).
constexpr float kPlannerMargin = 0.1f;  // m
// The owner of a walker destination the global planner put in (a route point's is -1, a detour
// point's the obstacle's index).
constexpr int32_t kPlannerPoint = -2;
// The owner of a point setRoute puts in to even out the chords (evenOut): dropped and put in afresh
// whenever the route is set, so it never outlives the chords it was for.
constexpr int32_t kEvenPoint = -3;
// The owner of the point crowd steering walks towards (crowdSteer): dropped at each choice.
constexpr int32_t kCrowdPoint = -4;

// Navigation meshes built on this thread, shared by the actors that ask for the same one (every
// actor of a scene builds it at frame 0: hundreds of identical builds in a SteerSuite crowd). Per
// thread because a planner's queries are not thread-safe; an entry is reused only for the same
// parameters and the same obstacles, so a shared mesh is the one the actor would have built.
struct PlannerCacheEntry {
  GlobalPlannerParams params;
  std::vector<NavObstacle> obstacles;
  std::weak_ptr<const GlobalPlanner> planner;
};
bool sameParams(const GlobalPlannerParams& a, const GlobalPlannerParams& b) {
  return a.agentRadius == b.agentRadius && a.agentHeight == b.agentHeight && a.maxClimb == b.maxClimb &&
         a.cellSize == b.cellSize && a.cellHeight == b.cellHeight && a.margin == b.margin && a.useBounds == b.useBounds &&
         a.boundsMin == b.boundsMin && a.boundsMax == b.boundsMax && a.minObstacleHeight == b.minObstacleHeight &&
         a.includeOccluding == b.includeOccluding;
}
bool sameObstacles(const std::vector<NavObstacle>& a, const std::vector<NavObstacle>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].id != b[i].id || a[i].vertices != b[i].vertices || a[i].indices != b[i].indices) return false;
  return true;
}
std::shared_ptr<const GlobalPlanner> sharedPlanner(std::vector<NavObstacle> obstacles, const GlobalPlannerParams& gp) {
  thread_local std::vector<PlannerCacheEntry> cache;
  std::erase_if(cache, [](const PlannerCacheEntry& e) { return e.planner.expired(); });
  for (const PlannerCacheEntry& e : cache)
    if (sameParams(e.params, gp) && sameObstacles(e.obstacles, obstacles))
      if (auto p = e.planner.lock()) return p;
  auto p = std::make_shared<const GlobalPlanner>(GlobalPlanner::build(obstacles, gp));
  cache.push_back(PlannerCacheEntry{gp, std::move(obstacles), p});
  return p;
}

}  // namespace

NavigationAgent::NavigationAgent(Actor& actor, World& world, EventLog& log, const SceneDescription& scene,
                                 const ActorDesc& desc)
    : Agent("navigation." + actor.id()),
      actor_(actor),
      world_(world),
      log_(log),
      cycle_([&] {
        try {
          return loadWalkCycleShared(resolveAssetPath(scene, desc.walk));
        } catch (const Error& e) {
          throw Error("actor '" + actor.id() + "': walk: " + e.what());
        }
      }()),
      groundY_(desc.position.y),
      attention_(RequestChannel::of(actor.bundle().child("requests"))),
      request_(actor.bundle().child("walk").addContinuous<WalkRequest>("request", WalkRequest{},
                                                                     {"walk to a floor point (transient: every write is one request)"})),
      placeComm_(actor.bundle().child("walk").addContinuous<glm::vec3>(
          "place", glm::vec3(0.0f), {"put the body at this floor point at once and stand (transient)"})),
      walkingComm_(actor.bundle().child("walk").addContinuous<bool>("walking", false, {"the actor is walking"})),
      arrivedComm_(actor.bundle().child("walk").addContinuous<bool>("arrived", false,
                                                                   {"the actor has stopped at the end of its path"})),
      plantedComm_(actor.bundle().child("walk").addContinuous<int>("planted", 0, {"the planted foot: 0 left, 1 right", 0, 1})),
      stoppedForComm_(actor.bundle().child("walk").addContinuous<int>("stopped_for", -1,
                                                                     {"object index the actor has stopped for, or -1"})),
      speedingForComm_(actor.bundle().child("walk").addContinuous<int>("speeding_for", -1,
                                                                      {"object index the actor speeds up to pass in front of, or -1"})),
      steppingOverComm_(actor.bundle().child("walk").addContinuous<int>(
          "stepping_over", -1, {"object index the actor is stepping over (planned to done), or -1"})),
      destinationComm_(actor.bundle().child("walk").addContinuous<glm::vec3>("destination", desc.position,
                                                                            {"the next point the actor walks to, world [m]"})),
      layer_(actor.bundle().child("motion").addContinuous<PoseLayer>("walk", PoseLayer{}, {"the walk generator's pose layer"})),
      immediateTtc_(&actor.attention().get<double>("immediate_ttc")),
      radius_(&actor.attention().get<double>("perception_radius")),
      monitorProbability_(&actor.attention().get<double>("peripheral_monitor_probability")),
      walker_(cycle_) {
  request_.setTransient(true);
  request_.subscribe(*this);
  placeComm_.setTransient(true);
  placeComm_.subscribe(*this);
  for (const ParamSpec& p : kWalkingParams) walkingParams_.push_back(&actor.walking().comm(p.name));
  for (const glm::vec3& d : desc.destinations) sceneRoute_.push_back(xz(d));
  // The scene's own feature (the keyed comm has no value before frame 0).
  fields_ = desc.features.count("field") && desc.features.at("field") > 0;
  if (fields_) eyeHeight_ = fielderEyeHeight(cycle_);
  reset();
}

NavigationAgent::Params NavigationAgent::params() const {
  // Each parameter's place in kWalkingParams, found once: scanning the names for every parameter
  // every frame was a tenth of the agent's time.
  auto at = [](std::string_view name) {
    for (size_t i = 0; i < std::size(kWalkingParams); ++i)
      if (std::string_view(kWalkingParams[i].name) == name) return i;
    return std::size(kWalkingParams);
  };
  static const size_t iSpeed = at("speed_modifier"), iSafe = at("safe_ttc"), iStop = at("stop_ttc"),
                      iImminent = at("imminent_ttc"), iUpMod = at("speed_up_modifier"), iUpExt = at("speed_up_extent"),
                      iClear = at("walk_around_clearance"), iAngle = at("collision_angle_tolerance"),
                      iRight = at("right_bias"), iMax = at("max_speed"), iGating = at("attention_gating"),
                      iRadius = at("body_radius"), iCrowd = at("crowd_steering");
  auto get = [&](size_t i) { return i < std::size(kWalkingParams) ? num(walkingParams_[i]) : 0.0; };
  Params p;
  p.speedModifier = get(iSpeed);
  p.safeTtc = get(iSafe);
  p.stopTtc = std::min(get(iStop), p.safeTtc);
  p.imminentTtc = get(iImminent);
  p.speedUpModifier = get(iUpMod);
  p.speedUpExtent = get(iUpExt);
  p.clearance = get(iClear);
  p.angleTol = get(iAngle);
  p.rightBias = get(iRight);
  p.maxSpeed = get(iMax);
  p.gating = get(iGating) != 0;
  p.crowd = get(iCrowd) != 0;
  // The actor's own body radius (walking.body_radius; a table without it: the shared default).
  p.bodyRadius = iRadius < std::size(kWalkingParams) ? static_cast<float>(get(iRadius)) : kBodyRadius;
  p.immediateTtc = *immediateTtc_->ptr();
  p.monitorProbability = *monitorProbability_->ptr();
  p.radius = *radius_->ptr();
  return p;
}

PlanarFrame NavigationAgent::keyedStart() const {
  const glm::vec3 p = actor_.body().position.keyedAt(0).value_or(glm::vec3(0.0f));
  const glm::quat q = actor_.body().orientation.keyedAt(0).value_or(glm::quat(1, 0, 0, 0));
  return PlanarFrame{xz(p), yawOfQuat(q)};
}

void NavigationAgent::reset() {
  gaze_ = GazeSource(actor_);  // every agent's comms exist by now
  const CommBundle* g = actor_.bundle().findChild("gaze");
  focusKind_ = findComm<int>(g, "focus_kind");
  focusObject_ = findComm<int>(g, "focus_object");
  aware_ = findComm<std::vector<int32_t>>(g, "aware");
  lookSource_ = findComm<int>(g, "look_source");
  walker_.start(keyedStart());
  owners_.clear();
  for (const glm::vec2& d : sceneRoute_) {
    walker_.addDestination(d);
    owners_.push_back(-1);
  }
  savedRoute_.clear();
  savedOwners_.clear();
  requests_.clear();
  places_.clear();
  threats_.clear();
  inPath_.clear();
  captured_.clear();
  fix_ = Fixation{};
  layerWeight_ = 0;
  faceYaw_ = 0;
  active_ = face_ = arrived_ = wasWalking_ = 0;
  stoppedFor_ = speedingFor_ = -1;
  steppingOver_ = -1;
  lastLanded_ = -1;
  stoppedAt_ = -1;
  patience_ = 0;
  shuffleUntil_ = -1;
  dropCrowd();
  crowdNext_ = 0;
  // Default parameters: keyed comms have no value before frame 0 (the real ones are taken when a
  // step over begins), and the planner's bytes are part of the state.
  std::memset(stepBuf_, 0, sizeof stepBuf_);
  new (stepBuf_) StepOverPlanner(StepOverParams{});
  std::memset(fieldBuf_, 0, sizeof fieldBuf_);
  new (fieldBuf_) Fielding{vision::LotFielder(eyeHeight_, FielderParams{}.lot), {}, {}, {}, {}, {}, -1, 0};
  stateText_.clear();
}

StepOverParams NavigationAgent::stepParams() const {
  auto get = [&](const char* name) {
    for (size_t i = 0; i < std::size(kWalkingParams); ++i)
      if (std::string_view(kWalkingParams[i].name) == name) return static_cast<float>(num(walkingParams_[i]));
    return 0.0f;
  };
  StepOverParams sp;
  sp.maxStepHeight = get("max_step_height");
  sp.maxStepWidth = get("max_step_width");
  sp.tendency = get("step_over_tendency");
  sp.leadClearance = get("lead_clearance");
  sp.trailClearance = get("trail_clearance");
  sp.leadCross = get("lead_cross_fraction");
  sp.trailCross = get("trail_cross_fraction");
  return sp.clamped();
}

void NavigationAgent::newStepper() {
  std::memset(stepBuf_, 0, sizeof stepBuf_);
  new (stepBuf_) StepOverPlanner(stepParams());
}

void NavigationAgent::paramChanged(CommBase& c) {
  if (&c == &request_ && request_.hasValue() && request_.ptr()->finite()) requests_.push_back(*request_.ptr());
  if (&c == &placeComm_ && placeComm_.hasValue() && std::isfinite(placeComm_.ptr()->x) && std::isfinite(placeComm_.ptr()->z))
    places_.push_back(*placeComm_.ptr());
}

void NavigationAgent::activate() {
  if (active_) return;
  actor_.body().position.hold(index());
  actor_.body().orientation.hold(index());
  actor_.state.hold(index());
  active_ = 1;
}

void NavigationAgent::syncRoute() {
  // The walker drops destinations from the front as it passes them (all of them at the curve's end).
  const size_t n = walker_.destinations().size();
  if (owners_.size() > n) owners_.erase(owners_.begin(), owners_.begin() + static_cast<long>(owners_.size() - n));
}

// The walk generator's Kochanek-Bartels curve takes each point's tangent from both of its chords,
// so a short chord followed by a long one (a detour point a metre away, then a goal 60 m on) gives
// the near point a tangent of tens of metres, and the curve loops metres back before it goes on
// (issue 11's crowds walked backwards for seconds). A chord more than kChordRatio times the one
// before it (and over kChordSplit) is cut by points at distances growing by that ratio, which
// leave the route's line unchanged (owner kEvenPoint).
static constexpr float kChordRatio = 3.0f;
static constexpr float kChordSplit = 3.0f;  // m
static void evenOut(glm::vec2 from, const std::vector<glm::vec2>& pts, const std::vector<int32_t>& owners,
             std::vector<glm::vec2>& outPts, std::vector<int32_t>& outOwners) {
  outPts.clear();
  outOwners.clear();
  glm::vec2 prev = from;
  float before = -1;  // the chord before (none for the first)
  for (size_t i = 0; i < pts.size(); ++i) {
    if (owners[i] == kEvenPoint) continue;  // put in afresh below
    const glm::vec2 d = pts[i] - prev;
    float len = glm::length(d);
    if (before > 1e-3f && len > kChordSplit && len > kChordRatio * before) {
      const glm::vec2 u = d / len;
      float at = 0, last = before;
      while (len - at > kChordRatio * last && len - at > kChordSplit) {
        last *= kChordRatio - 1.0f;  // each chord twice the one before: the remainder stays within kChordRatio of it
        at += last;
        outPts.push_back(prev + u * at);
        outOwners.push_back(kEvenPoint);
      }
      len -= at;
    }
    outPts.push_back(pts[i]);
    outOwners.push_back(owners[i]);
    before = len;
    prev = pts[i];
  }
}

void NavigationAgent::setRoute(const std::vector<glm::vec2>& pts, const std::vector<int32_t>& owners) {
  while (!walker_.destinations().empty()) walker_.removeDestination(static_cast<int>(walker_.destinations().size()) - 1);
  static thread_local std::vector<glm::vec2> even;
  static thread_local std::vector<int32_t> evenOwners;
  evenOut(walker_.body().p, pts, owners, even, evenOwners);
  for (const glm::vec2& p : even) walker_.addDestination(p);
  owners_ = evenOwners;
}

void NavigationAgent::clearDetours(int32_t object) {
  std::vector<glm::vec2> pts;
  std::vector<int32_t> own;
  const auto& d = walker_.destinations();
  for (size_t i = 0; i < d.size(); ++i)
    if (owners_[i] != object) {
      pts.push_back(d[i]);
      own.push_back(owners_[i]);
    }
  if (pts.size() != d.size()) setRoute(pts, own);
}

void NavigationAgent::applyRequest(const WalkRequest& r, const FrameContext&) {
  if (!active_) walker_.start(PlanarFrame{xz(*actor_.body().position.ptr()), yawOfQuat(*actor_.body().orientation.ptr())});
  const PlanarFrame body = walker_.body();
  const glm::vec2 goal = xz(r.position);
  std::vector<glm::vec2> pts;
  std::vector<int32_t> own;
  face_ = r.faceAtEnd != 0;
  faceYaw_ = glm::radians(r.yawDeg);
  if (face_) {
    // An approach point one step before the goal along the final heading, so the actor arrives
    // roughly facing it (the rest is turned on the spot) - only when the goal is far enough.
    const glm::vec2 fwd = rotateYaw({0, 1}, faceYaw_);
    const float sl = std::max(0.3f, cycle_->stepLength());
    const glm::vec2 pre = goal - 2.0f * sl * fwd;
    if (glm::length(pre - body.p) > 2.0f * sl && glm::dot(pre - body.p, goal - body.p) > 0) {
      pts.push_back(pre);
      own.push_back(-1);
    }
  }
  pts.push_back(goal);
  own.push_back(-1);
  dropAvoidance();  // a new path: what was being avoided on the old one no longer applies
  setRoute(pts, own);
  planRoute();
  arrived_ = 0;
  activate();
}

// The direction of the path where the body is: the body's own yaw sways with each step by more
// than the collision test's "roughly the same bearing". `body` is w.body() now (a caller that has
// it passes it: each body() evaluates the walk cycle).
static glm::vec2 headingOf(const WalkGenerator& w, const PlanarFrame& body) {
  const KochanekBartelsSpline& s = w.path();
  if (w.walking() && s.points().size() > 1) {
    const glm::vec2 d = s.derivative(s.nearestParameter(body.p));
    const float l = glm::length(d);
    if (l > 1e-5f) return d / l;
  }
  return rotateYaw({0, 1}, body.yaw);
}

glm::vec2 NavigationAgent::heading() const { return headingOf(walker_, walker_.body()); }

float NavigationAgent::walkSpeed() const {
  if (!walker_.walking()) return 0.0f;
  const WalkTransforms& t = walker_.transforms();
  return cycle_->speed() * t.speedModifier * t.extentLength;
}

void NavigationAgent::event(EventType type, int32_t object, double value) {
  log_.add(Event{type, EventReason::None, static_cast<int32_t>(actor_.body().index()), object, value});
}

void NavigationAgent::sendRequest(AttentionRequest::Kind kind, int32_t object, bool glance) {
  AttentionRequest r;
  r.kind = kind;
  r.target = AttentionRequest::Object;
  r.object = object;
  r.requester = key();
  r.id = static_cast<uint32_t>(object);
  if (kind == AttentionRequest::Monitor) {
    r.interval = kMonitorInterval;
    r.hasMinDistance = true;
    r.minDistance = kMonitorMinDistance;
  }
  if (kind == AttentionRequest::Immediate) {
    r.glance = glance ? 1 : 0;
    r.hasMinDistance = true;
    r.minDistance = 0.0;
  }
  attention_.in.set(r);
}

NavigationAgent::Threat* NavigationAgent::findThreat(int32_t object) {
  for (Threat& t : threats_)
    if (t.object == object) return &t;
  return nullptr;
}

// Path vision (4.4.6, 6.3): obstacles in the corridor ahead that the actor can see. One entering
// it is judged once: an immediate gaze when it is moving into the path or its TTC is low, else a
// monitor request with the set probability (attention.peripheral_monitor_probability, one keyed
// draw per entry), and it joins the aware list either way. An obstacle in the path near the centre
// of the gaze (within kCentralDeg of it) is seen, not just glimpsed: it captures attention (an
// immediate glance at the nearest such one, again kRecapture after the last look at it while it
// stays in the corridor), so an actor looking where it is going fixates what is in its way and one
// looking around does not.
void NavigationAgent::pathVision(const Params& p, const FrameContext& ctx) {
  // Scratch kept between calls (cleared here, copied out at the end into members that keep their
  // capacity): two fresh vectors per actor per frame were allocations on the hot path.
  static thread_local std::vector<int32_t> now;
  static thread_local std::vector<Captured> captured;
  now.clear();
  captured.clear();
  const float now_ = static_cast<float>(ctx.time);
  if (walker_.walking()) {
    const PlanarFrame b = walker_.body();
    const glm::vec2 fwd = headingOf(walker_, b), left = leftOf(fwd);
    const glm::vec3 eye = gaze_.eye(), gaze = gaze_.gazeDir();
    const glm::vec2 gazeFlat = xz(gaze);
    const float gazeLen = glm::length(gazeFlat);
    const float reach = std::min(static_cast<float>(p.radius), kPathLookahead);
    const uint32_t self = actor_.body().index();
    const float speed = walkSpeed();
    const int32_t focus =
        focusKind_ && focusObject_ && focusKind_->hasValue() && *focusKind_->ptr() == 1 ? *focusObject_->ptr() : -1;
    RandomStream rng = random("path_vision");
    const bool busy = lookSource_ && lookSource_->hasValue() && *lookSource_->ptr() == static_cast<int>(LookSource::Immediate);
    int32_t central = -1;
    float centralAlong = 1e30f;
    int32_t blind = -1;  // the nearest unlooked obstacle close ahead in the corridor beyond the periphery
    float blindAlong = 1e30f;
    // The corridor's objects: the strip along the heading holds every one the tests below keep
    // (a footprint's half width is at most its radius). Judged in index order: the grid's order
    // follows its filing history, which a restore changes, and the draws below must not.
    corridor_.clear();
    world_.inStrip(glm::vec3(b.p.x, 0, b.p.y), glm::vec3(fwd.x, 0, fwd.y), reach, p.bodyRadius + kCorridorMargin, 90.0f, reach,
                   [&](const PhysicalObject& o) { corridor_.push_back(o.index()); });
    std::sort(corridor_.begin(), corridor_.end());
    auto visit = [&](const PhysicalObject& o) {
      if (o.index() == self || !obstacle(o)) return;
      const int32_t id = static_cast<int32_t>(o.index());
      const Footprint fp = objectFootprint(o);
      const glm::vec2 r = fp.centre - b.p;
      const float along = glm::dot(r, fwd) - fp.halfWidthAlong(fwd);
      if (along <= 0 || along > reach) return;
      if (std::fabs(glm::dot(r, left)) > fp.halfWidthAlong(left) + p.bodyRadius + kCorridorMargin) return;
      if (!vision::inPeripheralVision(eye, gaze, o.centre())) {
        // Out of sight behind the periphery: a still one close ahead (TTC under immediate_ttc) that
        // has not been looked at turns the eyes back to it (below).
        if (!busy && speed > 1e-3f && along / speed < p.immediateTtc && glm::length(xz(seenVelocity(o))) < kStillSpeed &&
            !findThreat(id) &&
            !std::binary_search(captured_.begin(), captured_.end(), Captured{0, id},
                                [](const Captured& a, const Captured& c) { return a.object < c.object; }) &&
            along < blindAlong) {
          blind = id;
          blindAlong = along;
        }
        return;
      }
      now.push_back(id);
      const bool seenBefore = std::binary_search(inPath_.begin(), inPath_.end(), id);
      if (!seenBefore) {
        const float closing = speed - glm::dot(xz(seenVelocity(o)), fwd);
        const float ttc = closing > 1e-3f ? along / closing : 1e30f;
        // Something moving into the path captures attention at once; a still obstacle may be monitored.
        const bool approaching = glm::length(xz(seenVelocity(o))) >= kStillSpeed && closing > speed + kStillSpeed;
        if (ttc < p.immediateTtc || approaching) sendRequest(AttentionRequest::Immediate, id, !approaching);
        else if (rng.chance(p.monitorProbability)) sendRequest(AttentionRequest::Monitor, id, false);
        sendRequest(AttentionRequest::Aware, id, false);
      }
      // Central vision, unless it is being dealt with or was looked at within kRecapture.
      const auto seen = std::lower_bound(captured_.begin(), captured_.end(), id,
                                         [](const Captured& c, int32_t i) { return c.object < i; });
      float lastLook = -1e30f;
      if (seen != captured_.end() && seen->object == id) lastLook = seen->time;
      if (focus == id) lastLook = now_;
      if (lastLook > -1e30f) captured.push_back(Captured{lastLook, id});
      if (now_ - lastLook < kRecapture) return;
      if (busy || findThreat(id) || gazeLen < 1e-4f) return;
      const glm::vec2 toObj = fp.centre - xz(eye);
      const float dist = glm::length(toObj);
      if (dist < 1e-3f) return;
      const float off = std::acos(std::clamp(glm::dot(toObj / dist, gazeFlat / gazeLen), -1.0f, 1.0f));
      const float halfAngle = std::asin(std::min(1.0f, fp.halfWidthAlong(leftOf(toObj / dist)) / dist));
      if (off - halfAngle > glm::radians(kCentralDeg)) return;
      if (along < centralAlong) {
        central = id;
        centralAlong = along;
      }
    };
    for (uint32_t i : corridor_) visit(world_.object(i));
    // The nearest one in central vision is asked for (it counts as captured once it is fixated;
    // not while an immediate look holds the eyes, which would refuse it).
    if (central >= 0) {
      sendRequest(AttentionRequest::Immediate, central, true);
      sendRequest(AttentionRequest::Aware, central, false);
    } else if (blind >= 0) {
      // A walking actor whose gaze has turned so far from its path (a look at a place it has walked
      // past) that something close in its way is beyond the periphery looks back at it: it is on
      // the aware list (path vision saw it come into the corridor), just out of sight now.
      sendRequest(AttentionRequest::Immediate, blind, true);
    }
  }
  std::sort(now.begin(), now.end());
  std::sort(captured.begin(), captured.end(), [](const Captured& a, const Captured& b) { return a.object < b.object; });
  entered_.clear();
  std::set_difference(now.begin(), now.end(), inPath_.begin(), inPath_.end(), std::back_inserter(entered_));
  inPath_ = now;
  captured_ = captured;
}

// How close the path the actor is walking (the walk generator's curve from where the body is, for
// `ahead` metres along it) comes to a footprint (m). The straight line ahead is not where the actor
// goes when its curve bends - through a doorway, say, past the wall beside it.
static float pathClearance(const WalkGenerator& walker, const Footprint& fp, float ahead) {
  const KochanekBartelsSpline& s = walker.path();
  if (!walker.walking() || s.points().size() < 2) return -1.0f;
  const float t0 = s.nearestParameter(walker.body().p);
  glm::vec2 prev = s.point(t0);
  float best = fp.distanceTo(prev), along = 0.0f;
  for (float t = t0; t < s.maxParameter() && along < ahead;) {
    t = std::min(s.maxParameter(), t + 0.05f);
    const glm::vec2 q = s.point(t);
    along += glm::length(q - prev);
    prev = q;
    best = std::min(best, fp.distanceTo(q));
  }
  return best;
}

void NavigationAgent::detectCollisions(const Params& p, const FrameContext& ctx) {
  const float now = static_cast<float>(ctx.time);
  const glm::vec2 fwd = heading();
  const float speed = walkSpeed();
  const glm::vec3 eye = gaze_.eye();
  const glm::vec3 vel(fwd.x * speed, 0, fwd.y * speed);
  const float headingDeg = glm::degrees(std::atan2(fwd.x, fwd.y));
  const uint32_t self = actor_.body().index();
  vision::CollisionParams cp;
  cp.sameAngleDeg = static_cast<float>(p.angleTol);

  // Judges object o between a start state and now; reports a confirmed collision.
  auto judge = [&](const PhysicalObject& o, const vision::ViewerState& start, glm::vec3 objStart, const glm::quat& oriStart) {
    const vision::ViewerState end{eye, headingDeg, vel};
    const glm::vec3 ov = seenVelocity(o);
    const vision::CollisionJudgement j =
        vision::judgeCollision(start, end, boxAt(objStart, oriStart, o), boxAt(*o.position.ptr(), *o.orientation.ptr(), o), ov, cp);
    if (!j.collision()) {
      // 6.3.1 footnote 2: for a still object on the path the angle test is not needed - there will
      // be a collision unless the actor changes direction - and while the actor is turning (round
      // another obstacle) its bearing changes anyway. Fixated, it is on a collision course when the
      // walked curve runs into it.
      if (glm::length(xz(ov)) >= kStillSpeed) return;
      const Footprint fp = objectFootprint(o);
      const float room = std::max(kMissMargin, kPersonalSpace * clearanceFor(o, p.clearance));
      const glm::vec2 bp = walker_.body().p;
      const float dist = glm::length(fp.centre - bp);
      if (dist > kPathLookahead || glm::dot(fp.centre - bp, fwd) <= 0) return;
      const float c = pathClearance(walker_, fp, std::min(kPathLookahead, dist + 2.0f));
      if (c < 0 || c > p.bodyRadius + room) return;
      passOn(static_cast<int32_t>(o.index()), dist / std::max(speed, 0.1f), false, p, ctx);
      return;
    }
    const float ttc = j.ttc.seconds.value_or(-1.0f);
    if (j.verdict != vision::CollisionVerdict::InContact && !(ttc > 0)) return;
    const Footprint fp = objectFootprint(o);
    const Sweep a = sweep(fp, xz(eye), xz(ov) - xz(vel), kHorizon);
    const float room = std::max(kMissMargin, kPersonalSpace * clearanceFor(o, p.clearance));
    if (a.distance > p.bodyRadius + room) return;
    passOn(static_cast<int32_t>(o.index()), std::max(ttc, 0.0f), false, p, ctx);
  };

  if (p.gating) {
    const int32_t focus =
        focusKind_ && focusObject_ && focusKind_->hasValue() && *focusKind_->ptr() == 1 ? *focusObject_->ptr() : -1;
    if (focus < 0 || static_cast<size_t>(focus) >= world_.size() || static_cast<uint32_t>(focus) == self ||
        !obstacle(world_.object(static_cast<uint32_t>(focus)))) {
      fix_.object = -1;
      return;
    }
    const PhysicalObject& o = world_.object(static_cast<uint32_t>(focus));
    if (fix_.object != focus) {
      fix_ = Fixation{now, headingDeg, eye, vel, *o.position.ptr(), seenVelocity(o), glm::normalize(*o.orientation.ptr()), focus};
      return;
    }
    if (!walker_.walking() || now - fix_.start < kMinFixation) return;
    judge(o, vision::ViewerState{fix_.eye, fix_.headingDeg, fix_.velocity}, fix_.objPosition, fix_.objOrientation);
    // A long look is judged as a series of fixations: the bearing at the start of a look seconds
    // ago says nothing about where the two are heading now.
    if (now - fix_.start >= kMaxFixation)
      fix_ = Fixation{now, headingDeg, eye, vel, *o.position.ptr(), seenVelocity(o), glm::normalize(*o.orientation.ptr()), focus};
    return;
  }
  // Gating off: every obstacle nearby, every frame, over a virtual fixation extrapolated back.
  if (!walker_.walking()) return;
  scratch_.clear();
  world_.within(eye, static_cast<float>(std::min(p.radius, 30.0)), [&](const PhysicalObject& o) {
    if (o.index() != self && obstacle(o)) scratch_.push_back(o.index());
  });
  std::sort(scratch_.begin(), scratch_.end());
  for (uint32_t i : scratch_) {
    const PhysicalObject& o = world_.object(i);
    const glm::vec3 ov = seenVelocity(o);
    judge(o, vision::ViewerState{eye - vel * kVirtualFixation, headingDeg, vel}, *o.position.ptr() - ov * kVirtualFixation,
          *o.orientation.ptr());
  }
}

void NavigationAgent::imminentInPath(const Params& p, const FrameContext& ctx) {
  if (!walker_.walking()) return;
  const PlanarFrame b = walker_.body();
  const glm::vec2 fwd = headingOf(walker_, b), left = leftOf(fwd);
  const float speed = walkSpeed();
  const uint32_t self = actor_.body().index();
  auto test = [&](const PhysicalObject& o) {
    if (o.index() == self || !obstacle(o) || plannedAround(o)) return;
    if (findThreat(static_cast<int32_t>(o.index()))) return;
    const Footprint fp = objectFootprint(o);
    const glm::vec2 r = fp.centre - b.p;
    if (glm::dot(r, fwd) <= 0) return;
    const glm::vec2 v = xz(seenVelocity(o)) - fwd * speed;
    // The sweep can only come within reach if the footprint's circumcircle does: skip it when the
    // nearest approach of the centre, less that circle's radius, is clearly (1 mm) beyond reach.
    const float horizon = static_cast<float>(p.imminentTtc);
    const float reach = p.bodyRadius + kMissMargin;
    const float vv = glm::dot(v, v);
    const float tc = vv > 0 ? std::clamp(glm::dot(-r, v) / vv, std::min(horizon, 0.0f), std::max(horizon, 0.0f)) : 0.0f;
    if (glm::length(r + v * tc) - glm::length(fp.halfSize) > reach + 1e-3f) return;
    const Sweep a = sweep(fp, b.p, v, horizon);
    if (a.time <= 0 || a.distance > p.bodyRadius + kMissMargin) return;
    (void)left;
    event(EventType::ImminentInPath, static_cast<int32_t>(o.index()), a.time);
    passOn(static_cast<int32_t>(o.index()), a.time, true, p, ctx);
  };
  if (p.gating) {
    // 6.3.1 footnote 2: it is the peripheral vision agent watching the path that passes such an
    // object straight on - one the actor is aware of and can see now (in the periphery of its
    // gaze); an actor looking well away from its path does not see what it is about to walk into.
    // A still obstacle is judged by that agent when it comes into the path ahead (entered_, this
    // frame's newcomers to the corridor): seen then with a low TTC it goes straight on; seen
    // earlier, it had its chance of a monitor request or a look. A moving one is watched in the
    // periphery every frame (it may come into the path at any time).
    if (!aware_ || !aware_->hasValue()) return;
    const glm::vec3 eye = gaze_.eye(), gaze = gaze_.gazeDir();
    // A moving obstacle seen in the periphery that will come within reach of the body in under
    // attention.immediate_ttc at the present motions captures attention (an immediate look), as one
    // moving into the corridor does in path vision: a long obstacle crossing the path (a car)
    // enters the corridor only as it arrives, and by then the eyes may have turned from it.
    const bool busy = lookSource_ && lookSource_->hasValue() && *lookSource_->ptr() == static_cast<int>(LookSource::Immediate);
    const int32_t focus =
        focusKind_ && focusObject_ && focusKind_->hasValue() && *focusKind_->ptr() == 1 ? *focusObject_->ptr() : -1;
    auto comingIntoPath = [&](const PhysicalObject& o) {
      const int32_t id = static_cast<int32_t>(o.index());
      if (busy || focus == id || findThreat(id) || plannedAround(o) || !obstacle(o)) return;
      const glm::vec2 ov = xz(seenVelocity(o));
      if (glm::length(ov) < kStillSpeed) return;
      const Footprint fp = objectFootprint(o);
      if (glm::dot(fp.centre - b.p, fwd) + fp.halfWidthAlong(fwd) <= 0) return;  // behind
      const Sweep a = sweep(fp, b.p, ov - fwd * speed, static_cast<float>(p.immediateTtc));
      if (a.time <= 0 || a.distance > p.bodyRadius + kMissMargin) return;
      sendRequest(AttentionRequest::Immediate, id, false);
    };
    for (int32_t i : *aware_->ptr())
      if (i >= 0 && static_cast<size_t>(i) < world_.size()) {
        const PhysicalObject& o = world_.object(static_cast<uint32_t>(i));
        // (The cheap test first: most of what an actor is aware of is still and not new to its path.)
        if (glm::length(xz(seenVelocity(o))) < kStillSpeed && !std::binary_search(entered_.begin(), entered_.end(), i)) continue;
        if (!vision::inPeripheralVision(eye, gaze, o.centre())) continue;
        test(o);
        comingIntoPath(o);
      }
  } else {
    scratch_.clear();
    world_.within(glm::vec3(b.p.x, 0, b.p.y), std::max(1.0f, speed * static_cast<float>(p.imminentTtc) + 3.0f),
                  [&](const PhysicalObject& o) { scratch_.push_back(o.index()); });
    std::sort(scratch_.begin(), scratch_.end());
    for (uint32_t i : scratch_) test(world_.object(i));
  }
}

// With the global planner on, the static geometry it planned round is its business; the reactive
// agents keep the moving and the small (step-over) obstacles.
bool NavigationAgent::plannedAround(const PhysicalObject& o) const {
  return planner_ && !*o.person.ptr() && !*o.moving.ptr() && glm::length(xz(seenVelocity(o))) < kStillSpeed &&
         !(o.feature("step_over").value_or(0.0) > 0);
}

void NavigationAgent::passOn(int32_t object, float ttc, bool imminent, const Params& p, const FrameContext& ctx) {
  const PhysicalObject& obj = world_.object(static_cast<uint32_t>(object));
  if (plannedAround(obj)) return;
  Threat* t = findThreat(object);
  if (!t && glm::length(xz(seenVelocity(obj))) < kStillSpeed) {
    // A still obstacle the planned path keeps clear of (by the room the actor wants) is no
    // collision: the straight-line tests above judge the heading, not the bending path.
    const Footprint fp = objectFootprint(obj);
    const float room = std::max(kMissMargin, kPersonalSpace * clearanceFor(obj, p.clearance));
    const float ahead = std::min(kPathLookahead, glm::length(fp.centre - walker_.body().p) + 2.0f);
    if (pathClearance(walker_, fp, ahead) > p.bodyRadius + room) return;
  }
  if (t && !imminent && static_cast<float>(ctx.time) - t->reported > kReportAgain) {
    event(EventType::CollisionPredicted, object, ttc);  // confirmed again by a later fixation
    t->reported = static_cast<float>(ctx.time);
  }
  if (!t) {
    if (!imminent) event(EventType::CollisionPredicted, object, ttc);
    Threat n;
    n.reported = static_cast<float>(ctx.time);
    n.object = object;
    n.since = static_cast<float>(ctx.time);
    n.imminent = imminent ? 1 : 0;
    threats_.push_back(n);
    t = &threats_.back();
    sendRequest(AttentionRequest::Monitor, object, false);  // 6.4.3: keep an eye on it while passing
  }
  t->ttc = ttc;
  if (t->since == static_cast<float>(ctx.time) && t->action == 0) {
    // Classified when first passed on, and kept: the actor's own detour turns its heading, which
    // would otherwise make an oncoming walker look side-on half way round.
    const PhysicalObject& o = world_.object(static_cast<uint32_t>(object));
    const glm::vec2 r = objectFootprint(o).centre - walker_.body().p;
    t->kind = classifyCollision(heading(), r, xz(seenVelocity(o))) == CollisionKind::Frontal ? 0 : 1;
  }
  decide(*t, p, ctx);
}

void NavigationAgent::walkAround(Threat& t, const Params& p) {
  const PhysicalObject& o = world_.object(static_cast<uint32_t>(t.object));
  const PlanarFrame b = walker_.body();
  const glm::vec2 fwd = headingOf(walker_, b);
  Footprint fp = objectFootprint(o);
  const glm::vec2 ov = xz(seenVelocity(o));
  // Where the two meet: the obstacle's footprint moved on along the heading to the time of closest
  // approach. Its motion across the heading is not extrapolated: two walkers each aiming beside
  // where the other is going end up chasing each other to the same side.
  const Approach a = closestApproach(fp.centre - b.p, ov - fwd * walkSpeed());
  fp.centre += fwd * glm::dot(ov, fwd) * std::min(a.time, 10.0f);
  if (t.side != 0) {
    // Replanning: an obstacle now moving across towards the chosen side faster than the actor is
    // (another walker who chose the same side) is passed behind instead - the later to turn yields.
    glm::vec2 goal = b.p + fwd;
    for (size_t i = 0; i < owners_.size(); ++i)
      if (owners_[i] < 0) {
        goal = walker_.destinations()[i];
        break;
      }
    const glm::vec2 g = glm::length(goal - b.p) > 1e-3f ? glm::normalize(goal - b.p) : fwd;
    const float theirs = glm::dot(ov, leftOf(g)), mine = glm::dot(fwd * walkSpeed(), leftOf(g));
    if (theirs * static_cast<float>(t.side) > 0 && std::fabs(theirs) > std::fabs(mine) + kStillSpeed) t.side = -t.side;
  }
  if (t.side == 0) {
    RandomStream rng = random("side");
    t.side = chooseSide(fwd, fp.centre - b.p, ov, static_cast<float>(p.rightBias), rng.uniform());
  }
  const Detour d = detourPoints(b.p, fwd, fp, t.side, p.bodyRadius, clearanceFor(o, p.clearance));
  // The new points replace this obstacle's old ones, ahead of the rest of the route.
  std::vector<glm::vec2> pts;
  std::vector<int32_t> own;
  const float sl = std::max(0.3f, cycle_->stepLength());
  for (int i = 0; i < d.count; ++i) {
    glm::vec2 q = d.points[static_cast<size_t>(i)];
    // Seen late: a point nearer than a step moves on to a step ahead (a sharper turn, not none).
    const float along = glm::dot(q - b.p, fwd);
    if (along < sl) q += fwd * (sl - along);
    if (!pts.empty() && glm::dot(q - pts.back(), fwd) < 0.5f * sl) continue;
    pts.push_back(q);
    own.push_back(t.object);
  }
  // The rest of the route, with the new points put in where they come along the heading: ahead of
  // the rest when this obstacle is the nearest, but after the detour round a nearer obstacle (a far
  // obstacle's detour put first would cut that one short and walk into it).
  const auto& cur = walker_.destinations();
  std::vector<glm::vec2> rest;
  std::vector<int32_t> restOwn;
  for (size_t i = 0; i < cur.size(); ++i)
    if (owners_[i] != t.object) {
      rest.push_back(cur[i]);
      restOwn.push_back(owners_[i]);
    }
  if (!pts.empty()) {
    const float first = glm::dot(pts.front() - b.p, fwd);
    size_t k = 0;
    while (k < rest.size() && (restOwn[k] >= 0 || restOwn[k] == kEvenPoint) && glm::dot(rest[k] - b.p, fwd) < first) ++k;
    pts.insert(pts.begin(), rest.begin(), rest.begin() + static_cast<long>(k));
    own.insert(own.begin(), restOwn.begin(), restOwn.begin() + static_cast<long>(k));
    pts.insert(pts.end(), rest.begin() + static_cast<long>(k), rest.end());
    own.insert(own.end(), restOwn.begin() + static_cast<long>(k), restOwn.end());
  } else {
    pts = rest;
    own = restOwn;
  }
  if (pts.empty()) return;
  setRoute(pts, own);
  replanAfterDetour();
  t.action = 1;
  if (!(t.announced & 1)) {
    t.announced |= 1;
    event(EventType::WalkAround, t.object);
  }
}

// 6.4.1: a still, low, shallow obstacle is stepped over with probability tendency x feature,
// decided once per obstacle from this agent's keyed stream "step_over".
bool NavigationAgent::tryStepOver(Threat& t, const Params&) {
  if (t.stepping == 2) return false;
  if (t.stepping == 1) return true;
  const PhysicalObject& o = world_.object(static_cast<uint32_t>(t.object));
  if (*o.person.ptr() || glm::length(xz(seenVelocity(o))) >= kStillSpeed || steppingOver_ >= 0) {
    t.stepping = 2;
    return false;
  }
  const StepObstacle so = StepObstacle::fromObject(o);
  RandomStream rng = random("step_over");
  const StepOverDecision d = decideStepOver(so, heading(), cycle_->legLength(), stepParams(), rng.uniform());
  if (!d.stepOver) {
    t.stepping = 2;
    return false;
  }
  newStepper();
  stepper().begin(so, walker_);
  t.stepping = 1;
  t.action = 4;
  steppingOver_ = t.object;
  event(EventType::StepOver, t.object);
  return true;
}

void NavigationAgent::stopFor(Threat& t) {
  t.action = 3;
  if (!(t.announced & 4)) {
    t.announced |= 4;
    event(EventType::StopFor, t.object);
    sendRequest(AttentionRequest::Immediate, t.object, false);  // watch it go by (Figure 6.14)
  }
  if (stoppedFor_ >= 0) return;
  stoppedFor_ = t.object;
  savedRoute_ = walker_.destinations();
  savedOwners_ = owners_;
  setRoute({}, {});  // the walker stops at its next footfall
}

void NavigationAgent::resumeWalk() {
  if (stoppedFor_ < 0) return;
  const int32_t o = stoppedFor_;
  stoppedFor_ = -1;
  setRoute(savedRoute_, savedOwners_);
  savedRoute_.clear();
  savedOwners_.clear();
  event(EventType::Resume, o);
}

void NavigationAgent::decide(Threat& t, const Params& p, const FrameContext& ctx) {
  const PhysicalObject& o = world_.object(static_cast<uint32_t>(t.object));
  const bool moving = glm::length(xz(seenVelocity(o))) >= kStillSpeed;
  if (t.kind == 0) {
    // Frontal: walk around, however late (the detour then turns more sharply). Stopping for an
    // oncoming walker would leave both standing face to face.
    if (t.action == 3 || t.action == 4) return;
    if (tryStepOver(t, p)) return;
    walkAround(t, p);
    return;
  }
  // Side-on. A still obstacle never goes by: it is walked round however it lies.
  if (!moving) {
    if (t.action != 4) walkAround(t, p);
    return;
  }
  if (t.action == 2 || t.action == 3) return;  // committed
  if (t.ttc > p.safeTtc && canPassInFront(o, p)) {
    t.action = 2;
    speedingFor_ = t.object;
    if (!(t.announced & 2)) {
      t.announced |= 2;
      event(EventType::SpeedUpFor, t.object);
    }
  } else if ((t.imminent || (t.ttc < p.stopTtc && static_cast<float>(ctx.time) - t.reported <= kStaleJudgement)) &&
             static_cast<float>(ctx.time) >= shuffleUntil_) {
    // (Not while walking to a gap: it was chosen clear of every body the actor is aware of.)
    stopFor(t);
  }
}

// Whether speeding up gets the actor across a side-on obstacle's path before its front reaches
// the actor's: the time to contact of 6.3.1 is measured to the obstacle's nearest edge along the
// line of sight, which for a long obstacle (a car, 4 m) crossing at a right angle is well after
// its front reaches the crossing - a TTC just over safe_ttc had the actor step into the car's
// path as it arrived. Its own crossing is timed at the sped-up speed, starting a step from now
// (the transforms take effect from the next step). Motion along the heading, or crossing behind
// or away: no objection here (the thresholds decide, as before).
bool NavigationAgent::canPassInFront(const PhysicalObject& o, const Params& p) const {
  const glm::vec2 u = xz(seenVelocity(o));
  const float speed = glm::length(u);
  if (speed < kStillSpeed) return true;
  const glm::vec2 f = heading(), uh = u / speed;
  const float cross = f.x * uh.y - f.y * uh.x;  // sine of the crossing angle
  const float sinA = std::fabs(cross);
  if (sinA < 0.2f) return true;
  // Where the two lines meet: P + s f = C + tau u.
  const Footprint fp = objectFootprint(o);
  const glm::vec2 d = fp.centre - walker_.body().p;
  const float s = (d.x * uh.y - d.y * uh.x) / cross;  // along the heading (m)
  const float tau = (d.x * f.y - d.y * f.x) / cross / speed;  // for the obstacle's centre (s)
  if (s < 0 || tau < 0) return true;
  const float halfLong = fp.halfWidthAlong(uh), halfWide = fp.halfWidthAlong(leftOf(uh));
  const float frontArrives = tau - (halfLong + p.bodyRadius / sinA) / speed;
  const float fast = cycle_->speed() * static_cast<float>(p.speedModifier * p.speedUpModifier * p.speedUpExtent);
  const float v = p.maxSpeed > 0 ? std::min(fast, static_cast<float>(p.maxSpeed)) : fast;
  if (v < 1e-3f) return false;
  const float across = (s + halfWide / sinA + p.bodyRadius) / v + cycle_->period() * 0.5f;
  return across < frontArrives;
}

bool NavigationAgent::passed(const Threat& t, const Params& p) const {
  const PhysicalObject& o = world_.object(static_cast<uint32_t>(t.object));
  const PlanarFrame b = walker_.body();
  const glm::vec2 fwd = headingOf(walker_, b), left = leftOf(fwd);
  const Footprint fp = objectFootprint(o);
  const glm::vec2 r = fp.centre - b.p;
  const float along = glm::dot(r, fwd);
  if (along + fp.halfWidthAlong(fwd) < -p.bodyRadius) return true;  // behind the actor
  const glm::vec2 v = xz(seenVelocity(o)) - fwd * walkSpeed();
  const bool receding = glm::dot(r, v) > 0;
  const bool clearOfPath = std::fabs(glm::dot(r, left)) > fp.halfWidthAlong(left) + p.bodyRadius + kCorridorMargin;
  if (t.kind == 1 && receding && clearOfPath) return true;  // crossed the path, or its TTC is negative
  if (glm::length(r) > 20.0f && receding) return true;
  return false;
}

// Stopped for an obstacle that now stands still as well (two walkers stopped for each other):
// whether to go first (see the header comment).
bool NavigationAgent::resumeFirst(Threat& t, const PhysicalObject& o, const FrameContext& ctx) {
  const float now = static_cast<float>(ctx.time);
  if (glm::length(xz(seenVelocity(o))) >= kStillSpeed) {
    t.still = -1;
    return false;
  }
  if (t.still < 0) t.still = now;
  const glm::vec3 f = *o.orientation.ptr() * glm::vec3(0, 0, 1);
  const uint32_t self = actor_.body().index();
  if (goesFirst(walker_.body().p, heading(), objectFootprint(o).centre, xz(f), self < o.index())) return true;
  return now - t.still >= kYieldWait;
}

// How long until the obstacle is out of the actor's path corridor at its motion across the
// heading (s; 1e30 when it is not moving out of it).
float NavigationAgent::clearsPathIn(const PhysicalObject& o, const Params& p) const {
  const PlanarFrame b = walker_.body();
  const glm::vec2 left = leftOf(headingOf(walker_, b));
  const Footprint fp = objectFootprint(o);
  const float lateral = glm::dot(fp.centre - b.p, left);
  const float across = glm::dot(xz(seenVelocity(o)), left);
  const float half = fp.halfWidthAlong(left) + p.bodyRadius + kCorridorMargin;
  if (std::fabs(across) < kStillSpeed) return 1e30f;
  // Out on the side it is moving to: from where it is, or from the far side when it crosses.
  const float to = across > 0 ? half - lateral : half + lateral;
  return std::max(0.0f, to) / std::fabs(across);
}

// Impatience (see kPatience): stopped for an obstacle that stays in the way, the actor looks for a
// gap - of the headings kGapAngles round the way on, the one whose straight walk at the walk's
// speed stays clear longest (up to kGapHorizon) of every body it is aware of, at their present
// motions, and of the planner's walls - and walks to a point along it, then takes up its route
// (planned again from there). No heading clear for kGapMinTime: it waits a new patience.
void NavigationAgent::seekGap(const Params& p, const FrameContext& ctx) {
  const float now = static_cast<float>(ctx.time);
  if (stoppedFor_ < 0) {
    stoppedAt_ = -1;
    return;
  }
  if (walker_.walking()) return;  // still on its way to the stopping footfall
  if (stoppedAt_ < 0) {
    stoppedAt_ = now;
    RandomStream rng = random("patience");
    patience_ = kPatience * (1.0f + kPatienceJitter * static_cast<float>(rng.uniform()));
    return;
  }
  if (now - stoppedAt_ < patience_) return;
  const PhysicalObject& waited = world_.object(static_cast<uint32_t>(stoppedFor_));
  if (clearsPathIn(waited, p) < kClearsSoon) return;
  // The way on: to the first point of the saved route that is not right here.
  const glm::vec2 at = walker_.body().p;
  glm::vec2 way(0.0f);
  for (const glm::vec2& q : savedRoute_)
    if (glm::length(q - at) > 0.3f) {
      way = glm::normalize(q - at);
      break;
    }
  if (glm::length(way) < 0.5f) way = headingOf(walker_, walker_.body());
  const uint32_t self = actor_.body().index();
  const float speed = plainWalkSpeed(p);
  knownBodies(p, at, speed * kGapHorizon + 3.0f);
  if (p.gating) scratch_.push_back(static_cast<uint32_t>(stoppedFor_));
  std::sort(scratch_.begin(), scratch_.end());
  scratch_.erase(std::unique(scratch_.begin(), scratch_.end()), scratch_.end());
  constexpr int kSteps = 15;
  float bestTime = -1, bestAngle = 0;
  for (float angle : kGapAngles) {
    const glm::vec2 h = rotateYaw(way, glm::radians(angle));
    float clear = kGapHorizon;
    for (uint32_t i : scratch_) {
      const PhysicalObject& o = world_.object(i);
      if (i == self || !obstacle(o)) continue;
      const Footprint fp = objectFootprint(o);
      const glm::vec2 v = h * speed - xz(seenVelocity(o));
      const float d0 = fp.distanceTo(at);
      // Room kept: the body and kGapRoom; a body already closer than that (standing in contact)
      // only counts when the walk goes deeper into it.
      const float reach = std::min(p.bodyRadius + kGapRoom, d0 - 0.01f);
      for (int k = 1; k <= kSteps; ++k) {
        const float t = kGapHorizon * static_cast<float>(k) / kSteps;
        if (t >= clear) break;
        if (fp.distanceTo(at + v * t) < reach) {
          clear = kGapHorizon * static_cast<float>(k - 1) / kSteps;
          break;
        }
      }
      if (clear <= 0) break;
    }
    if (planner_ && clear > 0) {
      // The walls are the planner's: the straight walk must stay on its floor.
      for (int k = 1; k <= kSteps; ++k) {
        const float t = kGapHorizon * static_cast<float>(k) / kSteps;
        if (t >= clear) break;
        if (!planner_->walkable(at + h * speed * t)) {
          clear = kGapHorizon * static_cast<float>(k - 1) / kSteps;
          break;
        }
      }
    }
    if (clear > bestTime + 0.05f) {
      bestTime = clear;
      bestAngle = angle;
    }
  }
  const float sl = std::max(0.3f, cycle_->stepLength());
  const float length = std::min(kGapLength, bestTime * speed);
  if (bestTime < kGapMinTime || length < sl) {
    // No gap: wait another patience.
    stoppedAt_ = now;
    RandomStream rng = random("patience");
    patience_ = kPatience * (1.0f + kPatienceJitter * static_cast<float>(rng.uniform()));
    return;
  }
  const glm::vec2 gap = at + rotateYaw(way, glm::radians(bestAngle)) * length;
  const int32_t o = stoppedFor_;
  if (Threat* t = findThreat(o)) {
    t->action = 0;  // judged again from the gap like any obstacle
    t->still = -1;
  }
  std::vector<glm::vec2> pts{gap};
  std::vector<int32_t> own{o};  // a detour point (replanAfterDetour plans the way on from it)
  pts.insert(pts.end(), savedRoute_.begin(), savedRoute_.end());
  own.insert(own.end(), savedOwners_.begin(), savedOwners_.end());
  stoppedFor_ = -1;
  stoppedAt_ = -1;
  savedRoute_.clear();
  savedOwners_.clear();
  setRoute(pts, own);
  replanAfterDetour();
  shuffleUntil_ = now + length / std::max(speed, 0.1f);
  event(EventType::Resume, o);
}

// The bodies the actor knows of, into scratch_: its aware list (gating on), or every body within
// `range` m of `at` (gating off).
void NavigationAgent::knownBodies(const Params& p, glm::vec2 at, float range) {
  scratch_.clear();
  if (p.gating) {
    if (aware_ && aware_->hasValue())
      for (int32_t i : *aware_->ptr())
        if (i >= 0 && static_cast<size_t>(i) < world_.size()) scratch_.push_back(static_cast<uint32_t>(i));
  } else {
    world_.within(glm::vec3(at.x, 0, at.y), range, [&](const PhysicalObject& o) { scratch_.push_back(o.index()); });
  }
}

// m/s: the walk's speed at the actor's speed modifier (no speeding up), capped by max_speed.
float NavigationAgent::plainWalkSpeed(const Params& p) const {
  const float speed = cycle_->speed() * static_cast<float>(p.speedModifier);
  return p.maxSpeed > 0 ? std::min(speed, static_cast<float>(p.maxSpeed)) : speed;
}

// Crowd steering (see kCrowdGap and crowd_steering.h): the known bodies within `range` of the
// actor, walkers as discs and the rest as footprints.
void NavigationAgent::gatherCrowd(const Params& p, float range) {
  const uint32_t self = actor_.body().index();
  const glm::vec2 at = walker_.body().p;
  knownBodies(p, at, range);
  crowdNear_.clear();
  crowdBoxes_.clear();
  crowdBoxVel_.clear();
  for (uint32_t i : scratch_) {
    const PhysicalObject& o = world_.object(i);
    if (i == self || !obstacle(o)) continue;
    const Footprint fp = objectFootprint(o);
    if (fp.distanceTo(at) > range) continue;
    const glm::vec2 v = xz(seenVelocity(o));
    if (*o.person.ptr())
      crowdNear_.push_back(CrowdNeighbour{fp.centre, v, std::max(fp.halfSize.x, fp.halfSize.y), glm::length(v) >= kStillSpeed});
    else {
      crowdBoxes_.push_back(fp);
      crowdBoxVel_.push_back(v);
    }
  }
}

// How many bodies the actor knows of are within kCrowdGap of its own (edge to edge).
int NavigationAgent::crowdCount(const Params& p) const {
  const glm::vec2 at = walker_.body().p;
  int n = 0;
  for (const CrowdNeighbour& c : crowdNear_)
    if (glm::length(c.position - at) - c.radius - p.bodyRadius < kCrowdGap) ++n;
  return n;
}

// The way on while crowd steering: the walker's route, or the one kept while it stands.
void NavigationAgent::crowdWayOn(std::vector<glm::vec2>& pts, std::vector<int32_t>& own) const {
  if (crowdStopped_) planWayOn(crowdRoute_, crowdOwners_, pts, own);
  else planWayOn(walker_.destinations(), owners_, pts, own);
}

// The route points of `d` (owner -1: no detour, evening, crowd or planner points), with the
// planner's way between them planned afresh from where the actor is when the planner is on.
void NavigationAgent::planWayOn(const std::vector<glm::vec2>& d, const std::vector<int32_t>& o, std::vector<glm::vec2>& pts,
                                std::vector<int32_t>& own) const {
  pts.clear();
  own.clear();
  glm::vec2 from = walker_.body().p;
  for (size_t i = 0; i < d.size() && i < o.size(); ++i) {
    if (o[i] != -1) continue;
    if (planner_) {
      const PlannedPath pp = planner_->findPath(from, d[i]);
      if (pp.reached)
        for (size_t k = 1; k + 1 < pp.waypoints.size(); ++k) {
          pts.push_back(pp.waypoints[k]);
          own.push_back(kPlannerPoint);
        }
    }
    pts.push_back(d[i]);
    own.push_back(-1);
    from = d[i];
  }
}

void NavigationAgent::enterCrowd(const FrameContext& ctx) {
  if (stoppedFor_ >= 0) setRoute(savedRoute_, savedOwners_);  // the way on it had stopped on
  dropAvoidance();
  crowd_ = 1;
  crowdStopped_ = 0;
  crowdNext_ = static_cast<float>(ctx.time);
  crowdCalm_ = -1;
}

void NavigationAgent::leaveCrowd() {
  std::vector<glm::vec2> pts;
  std::vector<int32_t> own;
  crowdWayOn(pts, own);
  dropCrowd();
  setRoute(pts, own);
}

// Forgets the threats being avoided (their monitor requests purged), a route saved while stopped
// for one, and the stop, speed-up and shuffle under way.
void NavigationAgent::dropAvoidance() {
  for (const Threat& t : threats_) sendRequest(AttentionRequest::Purge, t.object, false);
  threats_.clear();
  savedRoute_.clear();
  savedOwners_.clear();
  stoppedFor_ = speedingFor_ = -1;
  stoppedAt_ = shuffleUntil_ = -1;
}

void NavigationAgent::dropCrowd() {
  crowd_ = 0;
  crowdCalm_ = -1;
  clearCrowdStop();
}

// Crowd steering walks on: no longer standing, nor keeping the route it stood on.
void NavigationAgent::clearCrowdStop() {
  crowdStopped_ = 0;
  crowdRoute_.clear();
  crowdOwners_.clear();
}

// Whether crowd steering drives the actor this frame (the one-at-a-time rules are then skipped).
bool NavigationAgent::crowdSteer(const Params& p, const FrameContext& ctx) {
  if (!p.crowd) {
    if (crowd_) leaveCrowd();
    return false;
  }
  if (steppingOver_ >= 0 || stepper().active() || (fields_ && fielding().phase == 1)) return false;
  const float now = static_cast<float>(ctx.time);
  const float speed = std::max(plainWalkSpeed(p), 0.1f);
  const CrowdSteeringParams cp;
  const float range = speed * cp.horizon + p.bodyRadius + 1.0f;
  const bool choose = !crowd_ || now + 1e-4f >= crowdNext_;
  if (!crowd_ || choose) gatherCrowd(p, range);
  if (!crowd_) {
    if (crowdCount(p) < kCrowdEnter) return false;
    enterCrowd(ctx);
  } else if (choose) {
    if (crowdCount(p) <= kCrowdLeave) {
      if (crowdCalm_ < 0) crowdCalm_ = now;
      if (now - crowdCalm_ >= kCrowdCalm) {
        leaveCrowd();
        return false;
      }
    } else {
      crowdCalm_ = -1;
    }
  }
  if (!choose) return true;
  crowdNext_ = now + kCrowdInterval;
  std::vector<glm::vec2> pts;
  std::vector<int32_t> own;
  crowdWayOn(pts, own);
  if (pts.empty()) {
    clearCrowdStop();  // nothing to walk to: it stands (arrived)
    return true;
  }
  const glm::vec2 at = walker_.body().p;
  const glm::vec2 toNext = pts.front() - at;
  const float dist = glm::length(toNext);
  const glm::vec2 way = dist > 1e-3f ? toNext / dist : heading();
  const glm::vec2 velocity = heading() * walkSpeed();
  std::function<bool(glm::vec2)> walkable;
  if (planner_) walkable = [this](glm::vec2 q) { return planner_->walkable(q); };
  const CrowdChoice c = chooseCrowdHeading(at, p.bodyRadius, way, speed, velocity, crowdNear_, crowdBoxes_, crowdBoxVel_, walkable, cp);
  if (c.stop) {
    crowdRoute_ = pts;
    crowdOwners_ = own;
    if (!crowdStopped_) {
      crowdStopped_ = 1;
      setRoute({}, {});  // the walker stops at its next footfall
    }
    return true;
  }
  clearCrowdStop();
  const float ahead = std::max(1.0f, speed * kCrowdAhead);
  if (std::fabs(c.angle) > 1e-4f || dist > ahead) {
    pts.insert(pts.begin(), at + c.heading * std::min(ahead, std::max(dist, 1.0f)));
    own.insert(own.begin(), kCrowdPoint);
  }
  setRoute(pts, own);
  return true;
}

void NavigationAgent::updateThreats(const Params& p, const FrameContext& ctx) {
  for (size_t i = 0; i < threats_.size();) {
    Threat& t = threats_[i];
    if (passed(t, p)) {
      const int32_t o = t.object;
      sendRequest(AttentionRequest::Purge, o, false);
      if (speedingFor_ == o) speedingFor_ = -1;
      threats_.erase(threats_.begin() + static_cast<long>(i));
      if (stoppedFor_ == o) resumeWalk();
      continue;
    }
    const PhysicalObject& o = world_.object(static_cast<uint32_t>(t.object));
    if (t.action == 3 && stoppedFor_ == t.object && !walker_.walking() && resumeFirst(t, o, ctx)) {
      resumeWalk();
      t.still = -1;
      t.action = 0;  // judged again from here like any obstacle (a still one in the path is walked round)
    }
    // The walking agents track what was passed on to them: TTC from the current motions.
    const Footprint fp = objectFootprint(o);
    // The body and the heading once (each call evaluates the walk cycle): nothing below moves the
    // walker before decide().
    const PlanarFrame body = walker_.body();
    const glm::vec2 bp = body.p, hd = headingOf(walker_, body);
    const glm::vec2 r = fp.centre - bp;
    const glm::vec2 v = xz(seenVelocity(o)) - hd * walkSpeed();
    const float dist = std::max(0.0f, glm::length(r) - fp.halfWidthAlong(glm::length(r) > 1e-4f ? r / glm::length(r) : hd) - p.bodyRadius);
    const float closing = glm::length(r) > 1e-4f ? -glm::dot(r, v) / glm::length(r) : 0.0f;
    t.ttc = closing > 1e-4f ? dist / closing : 1e30f;
    if (t.kind == 1 && t.action == 0) {
      // Carrying on until the stop threshold - while the two are still on a collision course.
      const Sweep a = sweep(fp, bp, v, kHorizon);
      const float room = std::max(kMissMargin, kPersonalSpace * clearanceFor(o, p.clearance));
      if (a.distance <= p.bodyRadius + room) {
        // Carrying on for it, the actor looks at it again once its last confirmation is
        // kReportAgain old (the collision detector then confirms it afresh), so that a stop
        // follows a recent judgement - a monitor request alone may wait behind other looks.
        const bool busy = lookSource_ && lookSource_->hasValue() && *lookSource_->ptr() == static_cast<int>(LookSource::Immediate);
        const bool onIt = focusKind_ && focusObject_ && focusKind_->hasValue() && *focusKind_->ptr() == 1 &&
                          *focusObject_->ptr() == t.object;
        if (static_cast<float>(ctx.time) - t.reported > kReportAgain && !busy && !onIt)
          sendRequest(AttentionRequest::Immediate, t.object, false);
        decide(t, p, ctx);
      }
    }
    ++i;
  }
}

// The navigation mesh for this actor: the floor eroded by its body radius plus kPlannerMargin, over
// the static obstacles' bounds and the planner's margin beyond them - widened, when they lie
// outside, to take in every actor's place and this actor's route (a route off the mesh could not
// be planned, and the reactive agents leave the static geometry to the planner). Nothing static:
// no planner.
std::shared_ptr<const GlobalPlanner> NavigationAgent::buildPlanner(const Params& p) const {
  GlobalPlannerParams gp;
  gp.agentRadius = std::clamp(p.bodyRadius + kPlannerMargin, 0.05f, 5.0f);
  std::vector<NavObstacle> obstacles = GlobalPlanner::staticObstacles(world_, gp);
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const NavObstacle& o : obstacles)
    for (const glm::vec3& v : o.vertices) {
      lo = glm::min(lo, xz(v));
      hi = glm::max(hi, xz(v));
    }
  if (!(lo.x <= hi.x)) return nullptr;
  lo -= glm::vec2(gp.margin);
  hi += glm::vec2(gp.margin);
  std::vector<glm::vec2> places(walker_.destinations().begin(), walker_.destinations().end());
  places.insert(places.end(), sceneRoute_.begin(), sceneRoute_.end());
  places.push_back(walker_.body().p);
  for (const PhysicalObject* o : world_.all())
    if (*o->person.ptr()) places.push_back(xz(*o->position.ptr()));
  bool inside = true;
  for (const glm::vec2& q : places)
    inside = inside && q.x > lo.x + 0.5f && q.y > lo.y + 0.5f && q.x < hi.x - 0.5f && q.y < hi.y - 0.5f;
  if (!inside) {
    for (const glm::vec2& q : places) {
      lo = glm::min(lo, q - glm::vec2(gp.margin));
      hi = glm::max(hi, q + glm::vec2(gp.margin));
    }
    gp.useBounds = true;
    gp.boundsMin = lo;
    gp.boundsMax = hi;
  }
  return sharedPlanner(std::move(obstacles), gp);
}

// After a detour round a moving obstacle, the planned way on is planned again from the detour's
// last point: the planner's points from before it may now lie behind the actor, across a wall.
void NavigationAgent::replanAfterDetour() {
  if (!planner_) return;
  const auto& d = walker_.destinations();
  size_t last = d.size();
  for (size_t i = 0; i < d.size(); ++i)
    if (owners_[i] >= 0) last = i;
  if (last == d.size()) return;
  std::vector<glm::vec2> pts(d.begin(), d.begin() + static_cast<long>(last) + 1);
  std::vector<int32_t> own(owners_.begin(), owners_.begin() + static_cast<long>(last) + 1);
  glm::vec2 from = d[last];
  size_t prev = last;
  for (size_t i = last + 1; i < d.size(); ++i) {
    if (owners_[i] == kPlannerPoint || owners_[i] == kEvenPoint) continue;
    const PlannedPath pp = planner_->findPath(from, d[i]);
    if (pp.reached) {
      for (size_t k = 1; k + 1 < pp.waypoints.size(); ++k) {
        pts.push_back(pp.waypoints[k]);
        own.push_back(kPlannerPoint);
      }
    } else {
      // No way from here (a detour point off the walkable floor, by a wall): keep the old planned
      // points, which at least go round the static geometry the reactive agents now ignore.
      for (size_t k = prev + 1; k < i; ++k)
        if (owners_[k] == kPlannerPoint) {
          pts.push_back(d[k]);
          own.push_back(kPlannerPoint);
        }
    }
    pts.push_back(d[i]);
    own.push_back(owners_[i]);
    from = d[i];
    prev = i;
  }
  setRoute(pts, own);
}

void NavigationAgent::planRoute() {
  if (!planner_) return;
  std::vector<glm::vec2> pts;
  std::vector<int32_t> own;
  planWayOn(walker_.destinations(), owners_, pts, own);
  setRoute(pts, own);
}

void NavigationAgent::advanceFrame(const FrameContext& ctx) {
  const Params p = params();
  const float dt = static_cast<float>(ctx.dt);
  if (ctx.frame == 0) {
    planner_.reset();
    if (num(&actor_.walking().comm("planner")) != 0) {
      try {
        planner_ = buildPlanner(p);
      } catch (const Error&) {
        planner_.reset();  // no mesh: the reactive agents alone (the route is unchanged)
      }
      planRoute();
    }
  }
  // An animator's key on the body takes it back from the walk: start again from there.
  if (active_ && !actor_.body().position.heldBy(index())) {
    active_ = 0;
    const std::vector<glm::vec2> route = walker_.destinations();
    const std::vector<int32_t> own = owners_;
    walker_.start(PlanarFrame{xz(*actor_.body().position.ptr()), yawOfQuat(*actor_.body().orientation.ptr())});
    setRoute(route, own);
    actor_.body().orientation.release();
    actor_.state.release();
    stateText_.clear();
  }
  if (!places_.empty()) {
    // Put there: standing, nothing to walk to or avoid (a request in the same frame still applies).
    const glm::vec2 at = xz(places_.back());
    places_.clear();
    dropAvoidance();
    dropCrowd();
    walker_.start(PlanarFrame{at, walker_.body().yaw});
    setRoute({}, {});
    face_ = 0;
    arrived_ = 1;
    wasWalking_ = 0;
    activate();
  }
  if (!requests_.empty()) {
    const WalkRequest r = requests_.back();
    requests_.clear();
    applyRequest(r, ctx);
    if (crowd_) {
      // The request's route is the way on now: chosen afresh against the crowd this frame.
      clearCrowdStop();
      crowdNext_ = 0;
    }
  }
  if (!active_ && !walker_.destinations().empty()) activate();

  if (active_ && !crowdSteer(p, ctx)) {
    pathVision(p, ctx);
    updateThreats(p, ctx);
    seekGap(p, ctx);
    detectCollisions(p, ctx);
    imminentInPath(p, ctx);
  }
  // Transforms: the actor's speed modifier, raised to pass in front of a side-on obstacle.
  WalkTransforms tr = walker_.transforms();
  tr.speedModifier = static_cast<float>(p.speedModifier);
  tr.extentLength = 1.0f;
  if (speedingFor_ >= 0) {
    tr.speedModifier *= static_cast<float>(p.speedUpModifier);
    tr.extentLength = static_cast<float>(p.speedUpExtent);
  }
  if (p.maxSpeed > 0) {
    const float v = cycle_->speed() * tr.speedModifier * tr.extentLength;
    if (v > p.maxSpeed) tr.speedModifier *= static_cast<float>(p.maxSpeed) / v;
  }
  if (fields_) field(ctx, lastLanded_ >= 0);
  const bool fieldingNow = fields_ && fielding().phase == 1;
  // While stepping over the planner sets the transforms; while fielding, the LOT steering does.
  if (!stepper().active() && !fieldingNow) walker_.setTransforms(tr);

  WalkFrame f;
  walker_.advance(active_ ? dt : 0.0f, f);
  lastLanded_ = f.landed;
  if (active_) {
    const StepOverUpdate u = stepper().update(walker_, f, dt, tr);
    for (const StepOverEvent& e : u.events) {
      if (steppingOver_ < 0) break;
      if (e.kind == StepOverEvent::Planned) sendRequest(AttentionRequest::Immediate, steppingOver_, true);  // 6.4.3
      if (e.kind == StepOverEvent::LeadCrossing) sendRequest(AttentionRequest::Purge, steppingOver_, false);
      if (e.kind == StepOverEvent::Aborted) {
        // Too late to step over: walked round instead (never ignored).
        if (Threat* t = findThreat(steppingOver_)) {
          t->stepping = 2;
          t->action = 0;
          walkAround(*t, p);
        }
      }
      if (e.kind == StepOverEvent::Done || e.kind == StepOverEvent::Aborted) steppingOver_ = -1;
    }
    if (steppingOver_ >= 0 && stepper().phase() == StepOverPhase::Crossing) lookAheadWhileCrossing();
  }
  syncRoute();
  if (active_) {
    const bool walking = walker_.walking();
    if (wasWalking_ && !walking && stoppedFor_ < 0 && !crowdStopped_ && walker_.destinations().empty()) {
      arrived_ = 1;
      event(EventType::Arrived, -1);
    }
    if (walking) arrived_ = 0;
    // Turning on the spot to the requested heading once there.
    if (arrived_ && face_) {
      const PlanarFrame b = walker_.body();
      const float d = wrapAngle(faceYaw_ - b.yaw);
      const float stepYaw = std::clamp(d, -kTurnRate * dt, kTurnRate * dt);
      if (std::fabs(d) > 1e-4f) {
        walker_.start(PlanarFrame{b.p, wrapAngle(b.yaw + stepYaw)});
        walker_.frame(f);
      } else {
        face_ = 0;
      }
    }
    wasWalking_ = walking ? 1 : 0;
    const bool turning = arrived_ && face_;
    const float target = (walking || !arrived_ || turning) ? 1.0f : 0.0f;
    const float rate = dt / (target > layerWeight_ ? kFadeIn : kFadeOut);
    layerWeight_ = target > layerWeight_ ? std::min(target, layerWeight_ + rate) : std::max(target, layerWeight_ - rate);
  }
  publish(f, ctx);
}

// 6.4.3: the actor does not look at the obstacle while stepping over it. The purge as the crossing
// starts takes away the requests for it; a look in progress (a monitor look, or undirected
// attention choosing it from the aware list) is replaced by a gaze ahead along the path, where the
// next steps go - an immediate request, served on the next frame, renewed when that gaze has ended.
void NavigationAgent::lookAheadWhileCrossing() {
  const bool onIt = focusKind_ && focusObject_ && focusKind_->hasValue() && *focusKind_->ptr() == 1 &&
                    *focusObject_->ptr() == steppingOver_;
  const bool ahead = lookSource_ && lookSource_->hasValue() && *lookSource_->ptr() == static_cast<int>(LookSource::Immediate) &&
                     focusKind_ && focusKind_->hasValue() && *focusKind_->ptr() == 2;
  if (!onIt && ahead) return;
  if (onIt) sendRequest(AttentionRequest::Purge, steppingOver_, false);
  const PlanarFrame b = walker_.body();
  const glm::vec2 p = b.p + headingOf(walker_, b) * kCrossingLookAhead;
  AttentionRequest r;
  r.kind = AttentionRequest::Immediate;
  r.target = AttentionRequest::Location;
  r.point = glm::vec3(p.x, groundY_, p.y);
  r.requester = key();
  r.id = static_cast<uint32_t>(steppingOver_);
  r.glance = 0;
  attention_.in.set(r);
}

// Fielding (3.5.2): the LOT strategy steers the walk while the ball is above the eyes.
void NavigationAgent::field(const FrameContext& ctx, bool stepStart) {
  Fielding& fl = fielding();
  if (fl.phase == 2) return;
  const float dt = static_cast<float>(ctx.dt);
  if (fl.ball < 0) {
    // The nearest moving object the actor would field.
    float best = 1e30f;
    for (size_t i = 0; i < world_.size(); ++i) {
      const PhysicalObject& o = world_.object(static_cast<uint32_t>(i));
      if (o.index() == actor_.body().index() || !(actor_.seenFeature(o, "field").value_or(0.0) > 0)) continue;
      const float d = glm::length(o.centre() - gaze_.eye());
      if (d < best) {
        best = d;
        fl.ball = static_cast<int32_t>(i);
      }
    }
    if (fl.ball < 0) return;
  }
  const PhysicalObject& b = world_.object(static_cast<uint32_t>(fl.ball));
  // The ball's motion as the eye sees it: velocity and acceleration from its change of position.
  const glm::vec3 pos = b.centre();
  const glm::vec3 vel = dt > 0 && fl.phase > 0 ? (pos - fl.lastBall) / dt : glm::vec3(0.0f);
  const glm::vec3 eye = gaze_.eye();
  if (fl.phase == 0) {
    const bool moved = ctx.frame > 0 && dt > 0 && glm::length(pos - fl.lastBall) > 0.5f * dt;
    fl.lastBall = pos;
    fl.lastEye = eye;
    if (!moved) return;  // not launched yet
    // The launch came part way through the frame: its displacement is no velocity to difference
    // for an acceleration (until two whole frames of flight, gravity is assumed).
    fl.lastBallVelocity = glm::vec3(0.0f);
    // Launched: look at it now, and keep looking (a monitor renewed every frame, no minimum distance).
    sendRequest(AttentionRequest::Immediate, fl.ball, false);
    AttentionRequest r;
    r.kind = AttentionRequest::Monitor;
    r.target = AttentionRequest::Object;
    r.object = fl.ball;
    r.requester = key();
    r.id = static_cast<uint32_t>(fl.ball);
    r.interval = std::max(1e-3, ctx.dt);
    attention_.in.set(r);
    fl.phase = 1;
    fl.lastPos = walker_.body().p;
    if (!active_) {
      walker_.start(PlanarFrame{xz(*actor_.body().position.ptr()), yawOfQuat(*actor_.body().orientation.ptr())});
      activate();
    }
    return;  // the strategy starts with the next frame's observation
  }
  const glm::vec3 acc = dt > 0 && fl.phase == 1 && glm::length(fl.lastBallVelocity) > 0 ? (vel - fl.lastBallVelocity) / dt
                                                                                        : glm::vec3(0, -9.81f, 0);
  const bool wasEngaged = fl.lot.engaged();
  const glm::vec2 here = walker_.body().p;
  if (dt > 0) fl.velocity = (here - fl.lastPos) / dt;
  fl.lastPos = here;
  const glm::vec3 want = fl.lot.desiredVelocity(vision::BallObservation{pos, vel, acc}, glm::vec3(here.x, 0, here.y),
                                                glm::vec3(fl.velocity.x, 0, fl.velocity.y));
  // One footstep at a time: re-aimed when a step starts, and when the strategy starts.
  const FielderParams fp;
  if (fl.lot.engaged() && (!wasEngaged || !walker_.walking() || stepStart)) {
    steerFielder(walker_, glm::vec2(want.x, want.z), fielderSpeedLimit(*cycle_, fp), fp);
    owners_.assign(walker_.destinations().size(), -1);
  }
  // Down through the eyes' height after rising above it: fielding is over, the actor stops.
  if (wasEngaged && fl.lastBall.y >= fl.lastEye.y && pos.y < eye.y && vel.y < 0) {
    fl.phase = 2;
    while (!walker_.destinations().empty()) walker_.removeDestination(0);
    owners_.clear();
    walker_.setTransforms(WalkTransforms{});
    sendRequest(AttentionRequest::Purge, fl.ball, false);
  }
  fl.lastBallVelocity = vel;
  fl.lastBall = pos;
  fl.lastEye = eye;
}

void NavigationAgent::publish(const WalkFrame& f, const FrameContext&) {
  const bool walking = walker_.walking();
  if (active_) {
    const PlanarFrame b = walker_.body();
    actor_.body().position.set(glm::vec3(b.p.x, groundY_, b.p.y));
    actor_.body().orientation.set(yawQuat(b.yaw));
    const std::string s = (stoppedFor_ >= 0 || crowdStopped_) && !walking ? "stopped" : steppingOver_ >= 0 ? "stepping_over" : walking ? "walking" : "standing";
    if (s != stateText_) {
      actor_.state.set(s);
      stateText_ = s;
    }
    PoseLayer l;
    l.pose = BodyPose::fromPose(f.pose, RigidTransform{f.root.rotation, f.root.translation + glm::vec3(0, groundY_, 0)});
    l.weight = layerWeight_;
    if (l.pose.finite()) layer_.set(l);
  } else {
    layer_.set(PoseLayer{});
  }
  walkingComm_.set(walking);
  arrivedComm_.set(arrived_ != 0);
  plantedComm_.set(walker_.planted());
  stoppedForComm_.set(stoppedFor_);
  speedingForComm_.set(speedingFor_);
  steppingOverComm_.set(steppingOver_);
  const auto& d = walker_.destinations();
  destinationComm_.set(d.empty() ? *actor_.body().position.ptr() : glm::vec3(d.front().x, groundY_, d.front().y));
}

void NavigationAgent::saveState(StateWriter& w) const {
  walker_.save(w);
  saveValue(w, owners_);
  saveValue(w, savedRoute_);
  saveValue(w, savedOwners_);
  saveValue(w, requests_);
  saveValue(w, places_);
  saveValue(w, threats_);
  saveValue(w, inPath_);
  saveValue(w, captured_);
  w.pod(fix_);
  w.pod(layerWeight_);
  w.pod(faceYaw_);
  w.pod(active_);
  w.pod(face_);
  w.pod(arrived_);
  w.pod(wasWalking_);
  w.pod(stoppedFor_);
  w.pod(speedingFor_);
  w.pod(steppingOver_);
  w.pod(lastLanded_);
  w.pod(stoppedAt_);
  w.pod(patience_);
  w.pod(shuffleUntil_);
  w.pod(crowd_);
  w.pod(crowdStopped_);
  w.pod(crowdNext_);
  w.pod(crowdCalm_);
  saveValue(w, crowdRoute_);
  saveValue(w, crowdOwners_);
  w.raw(stepBuf_, sizeof stepBuf_);
  w.raw(fieldBuf_, sizeof fieldBuf_);
  saveValue(w, stateText_);
}

void NavigationAgent::loadState(StateReader& r) {
  walker_.load(r);
  loadValue(r, owners_);
  loadValue(r, savedRoute_);
  loadValue(r, savedOwners_);
  loadValue(r, requests_);
  loadValue(r, places_);
  loadValue(r, threats_);
  loadValue(r, inPath_);
  loadValue(r, captured_);
  r.pod(fix_);
  r.pod(layerWeight_);
  r.pod(faceYaw_);
  r.pod(active_);
  r.pod(face_);
  r.pod(arrived_);
  r.pod(wasWalking_);
  r.pod(stoppedFor_);
  r.pod(speedingFor_);
  r.pod(steppingOver_);
  r.pod(lastLanded_);
  r.pod(stoppedAt_);
  r.pod(patience_);
  r.pod(shuffleUntil_);
  r.pod(crowd_);
  r.pod(crowdStopped_);
  r.pod(crowdNext_);
  r.pod(crowdCalm_);
  loadValue(r, crowdRoute_);
  loadValue(r, crowdOwners_);
  r.raw(stepBuf_, sizeof stepBuf_);
  r.raw(fieldBuf_, sizeof fieldBuf_);
  loadValue(r, stateText_);
}

NavigationAgent& addNavigationAgent(Timeline& timeline, Actor& actor, World& world, EventLog& log,
                                    const SceneDescription& scene, const ActorDesc& desc) {
  return timeline.add<NavigationAgent>(actor, world, log, scene, desc);
}

}  // namespace gp
