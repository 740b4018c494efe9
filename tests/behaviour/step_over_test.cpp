// Stepping over (thesis 6.4): a real walk generator walks straight at a 20 cm tall, 15 cm deep box
// and the step-over planner drives it. The test measures what a viewer would see: no foot inside
// the box, the lead and trail feet's clearance over its top while over it, and how far through its
// stride each foot is when it passes the box. Also the affordance test and the probability rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "agents/navigation/step_over.h"
#include "agents/random.h"
#include "world/scene_file.h"
#include "walk_test_util.h"

namespace gp {
namespace {

struct Box {
  float halfWidth = 0.3f, near = 0.0f, far = 0.15f, top = 0.2f;  // walking along +z from the origin
  StepObstacle obstacle() const {
    StepObstacle o;
    o.centre = {0.0f, 0.5f * (near + far)};
    o.halfSize = {halfWidth, 0.5f * (far - near)};
    o.height = top;
    o.stepOverFeature = 1.0f;
    return o;
  }
  bool inside(const glm::vec3& p) const { return std::abs(p.x) < halfWidth && p.z > near && p.z < far && p.y < top; }
  bool over(const glm::vec3& p) const { return std::abs(p.x) < halfWidth && p.z > near && p.z < far; }
};

struct FootTrack {
  std::vector<float> centreZ;  // heel-tip midpoint, per frame
  std::vector<glm::vec3> pts;  // sole points and the ankle and toe joints, 7 per frame
};

struct Crossing {
  bool found = false;
  float fraction = 0;       // of the stride when the foot's centre passed the box's centre
  float clearance = 1e9f;   // lowest foot point above the top while any foot point was over the box
  int order = 0;            // frame the foot first came over the box
};

struct StepOverRun {
  std::vector<int> planted;
  FootTrack feet[2];
  std::vector<StepOverEvent> events;
  std::vector<int> eventFrame;
  int penetrations = 0;
  float endZ = 0;  // the body beyond the box's far face at the end (m)
  bool walkingAtEnd = true;
  Crossing cross[2];
  int lead = -1;
};

StepOverRun run(const WalkCycle& cycle, const Box& box, float startZ, float beginAt, float seconds = 9.0f,
                float fps = 60.0f) {
  StepOverRun r;
  WalkGenerator g(std::make_shared<WalkCycle>(cycle));
  g.start({{0.0f, startZ}, 0.0f});
  g.addDestination({0.0f, box.far + 5.0f});
  StepOverPlanner planner;
  const Skeleton& s = cycle.skeleton();
  const int n = static_cast<int>(seconds * fps);
  bool begun = false;
  for (int i = 0; i < n; ++i) {
    WalkFrame f;
    g.advance(1.0f / fps, f);
    if (!begun && g.body().p.y > box.near - beginAt) {
      planner.begin(box.obstacle(), g);
      begun = true;
    }
    const StepOverUpdate u = planner.update(g, f, 1.0f / fps);
    for (const auto& e : u.events) {
      r.events.push_back(e);
      r.eventFrame.push_back(i);
    }
    r.planted.push_back(f.planted);
    const auto world = forwardKinematics(s, f.pose, f.root);
    for (int k = 0; k < 2; ++k) {
      glm::vec3 p[5];
      footSolePoints(s, world, k, p);
      r.feet[k].centreZ.push_back(0.5f * (p[0].z + p[4].z));
      for (const auto& q : p) r.feet[k].pts.push_back(q);
      r.feet[k].pts.push_back(world[static_cast<size_t>(s.joint(k == 0 ? Role::LeftFoot : Role::RightFoot))].translation);
      r.feet[k].pts.push_back(world[static_cast<size_t>(s.joint(k == 0 ? Role::LeftToe : Role::RightToe))].translation);
      bool in = false, over = false;
      float low = 1e9f;
      for (int j = 0; j < 7; ++j) {
        const glm::vec3& q = r.feet[k].pts[r.feet[k].pts.size() - 7 + static_cast<size_t>(j)];
        in = in || box.inside(q);
        over = over || (j < 5 && box.over(q));
        if (j < 5) low = std::min(low, q.y);
      }
      if (in) ++r.penetrations;
      if (over && f.planted != k) {
        if (!r.cross[k].found) r.cross[k].order = i;
        r.cross[k].found = true;
        r.cross[k].clearance = std::min(r.cross[k].clearance, low - box.top);
      }
    }
    if (i == n - 1) {
      r.endZ = g.body().p.y - box.far;
      r.walkingAtEnd = f.walking;
    }
  }
  // The stride of each foot round the box: from the frame its swing started (the other foot
  // planted) to the frame it landed, and the frame its centre passed the box's centre.
  const float bc = 0.5f * (box.near + box.far);
  for (int k = 0; k < 2; ++k) {
    if (!r.cross[k].found) continue;
    const auto& z = r.feet[k].centreZ;
    int i = r.cross[k].order;
    int a = i, b = i;
    while (a > 0 && r.planted[static_cast<size_t>(a - 1)] != k) --a;
    while (b + 1 < static_cast<int>(z.size()) && r.planted[static_cast<size_t>(b + 1)] != k) ++b;
    const float z0 = z[static_cast<size_t>(std::max(0, a - 1))], z1 = z[static_cast<size_t>(std::min<int>(b + 1, static_cast<int>(z.size()) - 1))];
    int c = a;
    while (c < b && z[static_cast<size_t>(c)] < bc) ++c;
    r.cross[k].fraction = (z[static_cast<size_t>(c)] - z0) / std::max(1e-6f, z1 - z0);
  }
  if (r.cross[0].found && r.cross[1].found) r.lead = r.cross[0].order < r.cross[1].order ? 0 : 1;
  return r;
}

void expectGoodCrossing(const StepOverRun& r, const char* name) {
  SCOPED_TRACE(name);
  ASSERT_GE(r.lead, 0) << "both feet must pass over the box";
  const Crossing& lead = r.cross[r.lead];
  const Crossing& trail = r.cross[1 - r.lead];
  std::printf("[%s] lead clearance %.3f m at %.0f%%, trail %.3f m at %.0f%%, %d frames inside the box, planned at a TTC "
              "difference of %.2f steps\n", name, lead.clearance, 100 * lead.fraction, trail.clearance, 100 * trail.fraction,
              r.penetrations, r.events.empty() ? 0.0f : r.events[0].ttcDifference);
  EXPECT_EQ(r.penetrations, 0) << "a foot went into the box";
  EXPECT_GE(lead.clearance, 0.10f);
  EXPECT_LE(lead.clearance, 0.25f);
  EXPECT_GE(trail.clearance, 0.35f);
  EXPECT_LE(trail.clearance, 0.65f);
  EXPECT_NEAR(lead.fraction, 0.80f, 0.10f);
  EXPECT_NEAR(trail.fraction, 0.35f, 0.10f);
  // The events in order: planned, lead crossing, trail crossing, done; planned is two steps before
  // the lead's crossing (during the lead's previous step) with the TTC difference in 1..2 steps.
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[0].kind, StepOverEvent::Planned);
  EXPECT_EQ(r.events[1].kind, StepOverEvent::LeadCrossing);
  EXPECT_EQ(r.events[2].kind, StepOverEvent::TrailCrossing);
  EXPECT_EQ(r.events[3].kind, StepOverEvent::Done);
  EXPECT_EQ(r.events[0].foot, r.lead);
  EXPECT_EQ(r.events[1].foot, r.lead);
  EXPECT_EQ(r.events[2].foot, 1 - r.lead);
  EXPECT_GE(r.events[0].ttcDifference, 1.0f);
  EXPECT_LT(r.events[0].ttcDifference, 2.0f);
  int landings = 0;
  for (int i = r.eventFrame[0] + 1; i <= r.eventFrame[1]; ++i)
    if (r.planted[static_cast<size_t>(i)] != r.planted[static_cast<size_t>(i - 1)]) ++landings;
  EXPECT_EQ(landings, 2) << "planned while the lead's previous step is taken";
  EXPECT_GT(r.endZ, 2.0f) << "walks on past the box";
}

TEST(StepOver, ProjectWalkClearsTheBox) {
  const auto t0 = std::chrono::steady_clock::now();
  const Box box;
  // Sighted from several distances, so the approach regulation starts from different phases.
  for (float startZ : {-4.0f, -4.3f, -4.55f, -8.0f}) {
    const StepOverRun r = run(walktest::walkCycle(walktest::kWalks[0]), box, startZ, startZ < -5 ? 6.0f : 3.0f, 12.0f);
    expectGoodCrossing(r, "walk.bvh");
  }
  std::printf("3 runs: %.2f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TEST(StepOver, CapturedWalksClearTheBox) {
  int ran = 0;
  for (const auto& wf : walktest::kWalks) {
    if (wf.project || walktest::walkPath(wf).empty()) continue;
    if (std::string(wf.name) == "sfu") continue;  // curves at its end: its cycle is not straight
    const StepOverRun r = run(walktest::walkCycle(wf), Box{}, -4.0f, 3.0f);
    expectGoodCrossing(r, wf.name);
    ++ran;
  }
  if (ran == 0) GTEST_SKIP() << "GEPPETTO_SHARED/mocap not found";
}

TEST(StepOver, WithoutThePlannerTheFootHitsTheBox) {
  // The same walk with the planner never started: the test's measure does see a penetration.
  const Box box;
  const StepOverRun r = run(walktest::walkCycle(walktest::kWalks[0]), box, -4.0f, -100.0f);
  EXPECT_GT(r.penetrations, 0);
}

TEST(StepOver, Affordance) {
  const float leg = 0.86f;
  StepOverParams p;
  StepObstacle o = Box{}.obstacle();
  StepOverDecision d = decideStepOver(o, {0, 1}, leg, p, 0.0);
  EXPECT_TRUE(d.affords);
  EXPECT_TRUE(d.stepOver);
  EXPECT_NEAR(d.heightRatio, 0.2f / leg, 1e-5f);
  EXPECT_NEAR(d.widthRatio, 0.15f / leg, 1e-5f);
  o.height = 0.6f * leg;  // 60 % of leg length: above the 40 % default and the 50 % maximum
  d = decideStepOver(o, {0, 1}, leg, p, 0.0);
  EXPECT_FALSE(d.affords);
  EXPECT_FALSE(d.stepOver);
  EXPECT_EQ(d.reason, "too high");
  p.maxStepHeight = 0.9f;  // clamped to 0.5
  EXPECT_FALSE(decideStepOver(o, {0, 1}, leg, p, 0.0).affords);
  o.height = 0.3f * leg;
  p.maxStepHeight = 0.25f;  // a cautious actor
  EXPECT_FALSE(decideStepOver(o, {0, 1}, leg, p, 0.0).affords);
  p.maxStepHeight = 0.4f;
  EXPECT_TRUE(decideStepOver(o, {0, 1}, leg, p, 0.0).affords);
  // Depth along the path: an umbrella lying along the path is too deep, across it is not.
  StepObstacle u;
  u.halfSize = {0.5f, 0.06f};
  u.height = 0.08f;
  EXPECT_TRUE(decideStepOver(u, {0, 1}, leg, p, 0.0).affords);
  const StepOverDecision along = decideStepOver(u, {1, 0}, leg, p, 0.0);
  EXPECT_FALSE(along.affords);
  EXPECT_EQ(along.reason, "too wide");
}

TEST(StepOver, ProbabilityIsTendencyTimesFeature) {
  const float leg = 0.86f;
  StepObstacle o = Box{}.obstacle();
  const int n = 4000;
  struct Case {
    float tendency, feature;
  };
  for (const Case c : {Case{0.9f, 1.0f}, Case{0.5f, 0.4f}, Case{1.0f, 0.0f}, Case{1.0f, 1.0f}, Case{0.7f, 0.7f}}) {
    StepOverParams p;
    p.tendency = c.tendency;
    o.stepOverFeature = c.feature;
    int yes = 0;
    for (int i = 0; i < n; ++i) {
      const double draw = unitDouble(keyedRandom(7, nameKey("anna"), nameKey("step_over"), i, 0));
      const StepOverDecision d = decideStepOver(o, {0, 1}, leg, p, draw);
      EXPECT_NEAR(d.probability, c.tendency * c.feature, 1e-6f);
      yes += d.stepOver ? 1 : 0;
    }
    const double q = c.tendency * c.feature, sd = std::sqrt(q * (1 - q) / n);
    EXPECT_NEAR(static_cast<double>(yes) / n, q, 4 * sd + 1e-9) << "tendency " << c.tendency << " feature " << c.feature;
  }
  // A refused obstacle is never stepped over, whatever the draw.
  o.height = 0.6f * leg;
  o.stepOverFeature = 1.0f;
  EXPECT_FALSE(decideStepOver(o, {0, 1}, leg, {}, 0.0).stepOver);
}

TEST(StepOver, TooLateIsAbortedNotIgnored) {
  // Started with the box half a step ahead: no room to place the feet, so the planner says so.
  const Box box;
  const StepOverRun r = run(walktest::walkCycle(walktest::kWalks[0]), box, -3.0f, 0.3f, 4.0f);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.front().kind, StepOverEvent::Aborted);
  EXPECT_FALSE(r.events.front().detail.empty());
}

TEST(StepOver, ShippedSceneUmbrellaIsSteppedOver) {
  // assets/scenes/nav_step_over.json: the umbrella affords stepping over for the actor's parameters
  // and, walked at straight from the actor's start, is crossed cleanly.
  const SceneDescription sc = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/nav_step_over.json");
  ASSERT_EQ(sc.objects.size(), 1u);
  ASSERT_EQ(sc.actors.size(), 1u);
  const ObjectDesc& u = sc.objects[0];
  ASSERT_EQ(u.shape.kind, ShapeDesc::Box);
  Box box;
  box.halfWidth = 0.5f * u.shape.box.x;
  box.near = u.position.z - 0.5f * u.shape.box.z;
  box.far = u.position.z + 0.5f * u.shape.box.z;
  box.top = u.shape.box.y;
  StepOverParams p;
  p.tendency = sc.actors[0].walking.value("step_over_tendency", 0.9f);
  p.maxStepHeight = sc.actors[0].walking.value("max_step_height", 0.4f);
  StepObstacle o = box.obstacle();
  o.stepOverFeature = static_cast<float>(u.features.at("step_over"));
  const StepOverDecision d = decideStepOver(o, {0, 1}, 0.86f, p, 0.999);
  EXPECT_TRUE(d.stepOver) << d.reason;
  ASSERT_GT(sc.actors[0].destinations.at(0).z, box.far + 3.0f);
  const StepOverRun r = run(walktest::walkCycle(walktest::kWalks[0]), box, sc.actors[0].position.z, 3.0f, 12.0f);
  expectGoodCrossing(r, "nav_step_over.json");
}

}  // namespace
}  // namespace gp
