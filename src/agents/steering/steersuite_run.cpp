#include "agents/steering/steersuite_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "agents/navigation/navigation_agent.h"
#include "agents/scene/simulation.h"
#include "comms/error.h"
#include "world/scene_params.h"

namespace gp::steersuite {

bool goalTarget(const Goal& g, glm::vec2& target) {
  if (g.type != Goal::SeekStaticTarget && g.type != Goal::FleeStaticTarget && g.type != Goal::SeekAxisAlignedBoxRegion)
    return false;
  target = {g.targetLocation.x, g.targetLocation.z};
  return true;
}

namespace {

bool goalReached(const Goal& g, glm::vec2 p, float radius) {
  glm::vec2 t;
  if (!goalTarget(g, t)) return true;  // nothing to walk to
  if (glm::length(p - t) <= radius) return true;
  if (g.type == Goal::SeekAxisAlignedBoxRegion && g.hasGoalRegion) {
    const Bounds& b = g.goalRegion;
    return p.x >= b.xmin && p.x <= b.xmax && p.y >= b.zmin && p.y <= b.zmax;
  }
  return false;
}

// Attention mode: each actor walks one goal at a time, as SteerSuite's agents seek them. The scene
// gives it only its first goal; when the body's floor point reaches the current one (the runner's
// rule, goalReached) the next is sent as a walk request, which the navigation agent plans (and the
// global planner routes) afresh. Handed the whole sequence as destinations, the walk generator stood
// still when the route ended where it began (simple-obstacle-example, simple-emitter).
// An actor that has reached its last goal is taken out of the others' way, as SteerSim removes it:
// its body is put (walk.place) at a parking place of its own kParkFrom metres away, beyond every
// actor's perception (30 m at most), so the others neither see nor avoid it. (Standing on the goal
// point it kept the others sharing that goal - 20 of them in 4-way-oncomming - from coming within
// their radius of it.)
class SteerGoals final : public gp::Agent {
 public:
  struct Spec {
    Actor* actor;
    std::vector<Goal> goals;
    float radius;
  };
  explicit SteerGoals(std::vector<Spec> specs) : gp::Agent("steersuite_goals"), specs_(std::move(specs)) {
    for (const Spec& s : specs_) {
      CommBundle* walk = s.actor->bundle().findChild("walk");
      CommBase* r = walk ? walk->find("request") : nullptr;
      if (!r || r->type() != typeid(WalkRequest))
        throw Error("steersuite goals (" + s.actor->id() + "): no walk.request (the actor has no navigation agent)");
      requests_.push_back(static_cast<Comm<WalkRequest>*>(r));
      CommBase* pl = walk->find("place");
      if (!pl || pl->type() != typeid(glm::vec3))
        throw Error("steersuite goals (" + s.actor->id() + "): no walk.place (the actor has no navigation agent)");
      places_.push_back(static_cast<Comm<glm::vec3>*>(pl));
    }
    goal_.assign(specs_.size(), 0);
  }
  Phase phase() const override { return Phase::Perception; }
  void reset() override { std::fill(goal_.begin(), goal_.end(), 0); }
  void advanceFrame(const FrameContext&) override {
    for (size_t i = 0; i < specs_.size(); ++i) {
      const Spec& s = specs_[i];
      const int before = goal_[i];
      const glm::vec3 b = *s.actor->body().position.ptr();
      while (goal_[i] < static_cast<int>(s.goals.size()) && goalReached(s.goals[static_cast<size_t>(goal_[i])], {b.x, b.z}, s.radius))
        ++goal_[i];
      if (goal_[i] == before) continue;
      if (goal_[i] >= static_cast<int>(s.goals.size())) {
        // Finished: parked 2 m from the next actor's place, in rows of 100.
        const float k = static_cast<float>(i % 100), row = static_cast<float>(i / 100);
        places_[i]->set(glm::vec3(kParkFrom + 2.0f * k, 0.0f, kParkFrom + 2.0f * row));
        continue;
      }
      glm::vec2 t;
      if (!goalTarget(s.goals[static_cast<size_t>(goal_[i])], t)) continue;
      WalkRequest r;
      r.position = glm::vec3(t.x, 0.0f, t.y);
      r.requester = static_cast<int32_t>(i);
      requests_[i]->set(r);
    }
  }
  void saveState(StateWriter& w) const override {
    const uint64_t n = goal_.size();
    w.pod(n);
    w.raw(goal_.data(), n * sizeof(int32_t));
  }
  void loadState(StateReader& r) override {
    const auto n = r.pod<uint64_t>();
    if (n != goal_.size()) throw std::logic_error("SteerGoals: state for another case");
    r.raw(goal_.data(), n * sizeof(int32_t));
  }

 private:
  std::vector<Spec> specs_;
  static constexpr float kParkFrom = 10000.0f;  // m, x and z of the first parking place
  std::vector<Comm<WalkRequest>*> requests_;
  std::vector<Comm<glm::vec3>*> places_;
  std::vector<int32_t> goal_;  // per actor: the goal it walks to (state)
};

// A figure for a note: at most four significant digits, no trailing zeros.
std::string noteFigure(double v) {
  std::ostringstream o;
  o << std::setprecision(4) << v;
  return o.str();
}
}  // namespace

RunResult runTestCase(const ExpandedCase& c, const RunOptions& o) {
  RunResult res;
  ConvertOptions co;
  if (o.seed) co.seed = *o.seed;
  res.converted = convertToScene(c, co);
  ConvertedCase& cc = res.converted;
  SceneDescription& scene = cc.scene;
  const size_t n = cc.actors.size();
  for (size_t i = 0; i < n; ++i) {
    ActorDesc& d = scene.actors[i];
    // The file's disc radius is the actor's body: its own avoidance and the cylinder others see.
    const ParamSpec* rs = findParam(walkingParams(), "body_radius");
    const double radius = cc.actors[i].radius;
    d.walking["body_radius"] = std::clamp(radius, rs->min, rs->max);
    if (radius < rs->min || radius > rs->max)
      res.notes.push_back(d.id + ": radius " + noteFigure(radius) + " m is outside walking.body_radius's " + noteFigure(rs->min) + ".." +
                          noteFigure(rs->max) + " m; its body uses " + noteFigure(d.walking["body_radius"].get<double>()) +
                          " m (the metrics use the file's radius)");
    // Walls and pillars are static: the global planner (issue 6's, Recast/Detour over them at frame
    // 0) gives the attention-steered actors their way round them, as DetourCrowd has its mesh.
    if (o.steering == Steering::Attention && o.planner) d.walking["planner"] = true;
    // Crowds: every aware body weighed at once where several are close (navigation_agent.h).
    if (o.steering == Steering::Attention && o.crowd) d.walking["crowd_steering"] = true;
    if (o.steering == Steering::Detour) d.attention["perception_radius"] = 0.1;
    if (o.steering == Steering::Attention) {
      // One goal at a time (SteerGoals): the scene's destinations are the first goal's target.
      d.destinations.clear();
      for (const Goal& g : cc.actors[i].goals) {
        glm::vec2 t;
        if (!goalTarget(g, t)) continue;
        d.destinations.push_back(glm::vec3(t.x, 0.0f, t.y));
        break;
      }
    }
  }
  res.timeLimit = cc.timeLimit;

  SimulationOptions so;
  so.seed = o.seed;
  so.cacheBudgetBytes = 64u << 20;  // a forward run never goes back: keep the cache small
  Simulation sim(scene, so);
  // SteerSuite's desired speed becomes the walk's speed: the walk cycle's own speed scaled by
  // walking.speed_modifier (the time scale of the walk), written into the scene as run too.
  for (const auto& agent : sim.timeline().agents()) {
    const auto* nav = dynamic_cast<const NavigationAgent*>(agent.get());
    if (!nav || !(nav->walker().cycle().speed() > 0)) continue;
    const float clip = nav->walker().cycle().speed();
    for (size_t i = 0; i < n; ++i) {
      float want = 0;
      for (float v : cc.actors[i].desiredSpeeds) want = std::max(want, v);
      if (!(want > 0)) continue;
      const double m = std::clamp(static_cast<double>(want / clip), 0.25, 4.0);
      if (m != static_cast<double>(want / clip))
        res.notes.push_back(scene.actors[i].id + ": desired speed " + noteFigure(want) + " m/s needs a walk speed modifier of " +
                            noteFigure(want / clip) + ", outside 0.25..4; it walks at " + noteFigure(m * clip) + " m/s");
      scene.actors[i].walking["speed_modifier"] = m;
      sim.applySet("actors." + scene.actors[i].id + ".walking.speed_modifier=" + std::to_string(m), 0);
    }
    break;  // one clip for every actor (convertToScene gives them all the default walk)
  }
  if (o.steering == Steering::Attention) {
    std::vector<SteerGoals::Spec> specs;
    for (size_t i = 0; i < n; ++i) specs.push_back({sim.actors()[i].get(), cc.actors[i].goals, cc.actors[i].radius});
    sim.timeline().add<SteerGoals>(std::move(specs));
  }
  DetourSteering* detour = nullptr;
  if (o.steering == Steering::Detour) {
    std::vector<DetourActorSpec> specs;
    for (size_t i = 0; i < n; ++i) {
      DetourActorSpec s;
      s.actor = sim.actors()[i].get();
      for (const Goal& g : cc.actors[i].goals) {
        glm::vec2 t;
        if (goalTarget(g, t)) s.goals.push_back(t);
      }
      s.radius = cc.actors[i].radius;
      float speed = 0;
      for (float v : cc.actors[i].desiredSpeeds) speed = std::max(speed, v);
      s.maxSpeed = speed > 0 ? speed : 1.3f;
      if (s.goals.empty()) continue;  // nothing to steer to
      specs.push_back(std::move(s));
    }
    detour = &sim.timeline().add<DetourSteering>(sim.world(), std::move(specs), o.detour);
  }

  Trajectories tr;
  tr.dt = 1.0 / scene.fps;
  for (const SteerActorInfo& a : cc.actors) tr.radii.push_back(a.radius);
  std::vector<int> goal(n, 0);
  std::vector<int> finishFrame(n, -1);
  auto positions = [&] {
    std::vector<glm::vec2> p(n);
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3 b = *sim.actors()[i]->body().position.ptr();
      p[i] = {b.x, b.z};
    }
    return p;
  };
  auto record = [&] {
    if (o.dump) *o.dump << sim.frameRecord().dump() << '\n';
  };
  int last = scene.frames - 1;
  if (o.maxSeconds > 0) last = std::min(last, static_cast<int>(std::ceil(o.maxSeconds * scene.fps)));
  const auto t0 = std::chrono::steady_clock::now();
  sim.timeline().goTo(0);
  record();
  tr.frames.push_back(positions());
  tr.enabled.push_back(std::vector<bool>(n, true));
  int f = 0;
  size_t active = n;
  while (f < last && active > 0) {
    ++f;
    sim.timeline().goTo(f);
    record();
    std::vector<glm::vec2> p = positions();
    std::vector<bool> en(n);
    for (size_t i = 0; i < n; ++i) {
      if (finishFrame[i] < 0) {
        const auto& goals = cc.actors[i].goals;
        while (goal[i] < static_cast<int>(goals.size()) && goalReached(goals[static_cast<size_t>(goal[i])], p[i], cc.actors[i].radius))
          ++goal[i];
        if (goal[i] >= static_cast<int>(goals.size())) {
          finishFrame[i] = f;
          --active;
        }
      }
      en[i] = finishFrame[i] < 0;
    }
    tr.frames.push_back(std::move(p));
    tr.enabled.push_back(std::move(en));
  }
  const auto t1 = std::chrono::steady_clock::now();
  res.frames = f;
  res.simulatedSeconds = f / scene.fps;
  res.stoppedEarly = active > 0 && f < scene.frames - 1;
  res.wallSeconds = std::chrono::duration<double>(t1 - t0).count();
  res.microsPerActorFrame = n && f ? 1e6 * res.wallSeconds / (static_cast<double>(n) * (f + 1)) : 0;
  if (detour) res.navPolygons = detour->navPolygons();

  res.metrics = computeMetrics(tr, c.obstacles);
  for (size_t i = 0; i < n; ++i) {
    AgentResult a;
    a.id = cc.actors[i].id;
    a.goals = static_cast<int>(cc.actors[i].goals.size());
    a.goalsReached = goal[i];
    a.reached = finishFrame[i] >= 0;
    a.finishTime = a.reached ? finishFrame[i] / scene.fps : 0;
    a.metrics = res.metrics.agents[i];
    res.reached += a.reached;
    res.agents.push_back(std::move(a));
  }
  return res;
}

}  // namespace gp::steersuite
