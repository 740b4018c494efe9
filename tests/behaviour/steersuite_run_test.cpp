// Running SteerSuite test cases (issue 11): the converted scene really runs with both steering
// modes - the attention-based navigation and DetourCrowd driving the same walk generators - and
// gives SteerSuite's metrics. The CI size runs a few small cases fully; GEPPETTO_FULL=1 runs every
// public case (and more/) in both modes to its time limit (hours for the 400-4000 agent cases).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "agents/steering/steersuite_run.h"
#include "world/steersuite/steersuite_reader.h"

namespace {

using namespace gp::steersuite;

std::string caseFile(const std::string& name) {
  const char* env = std::getenv("GEPPETTO_SHARED");
  const std::string shared = env && *env ? env : std::string(GEPPETTO_SOURCE_DIR) + "/../shared";
  return shared + "/steersuite/testcases/" + name;
}

bool full() {
  const char* e = std::getenv("GEPPETTO_FULL");
  return e && std::string(e) == "1";
}

struct Expected {
  const char* file;
  size_t agents;
  size_t obstacles;
  size_t emitters;
};

// Agent and obstacle counts after expansion, from the README's table of public files (the same
// table as tests/world/steersuite_reader_test.cpp).
const Expected kPublic[] = {
    {"3-squeeze.xml", 3, 2, 0},
    {"3-way-confusion-2.xml", 3, 0, 0},
    {"4-way-confusion.xml", 4, 0, 0},
    {"4-way-oncomming-square-obstacle.xml", 400, 5, 0},
    {"4-way-oncomming.xml", 80, 4, 0},
    {"almost-Vortex.xml", 12, 1, 0},
    {"basic-office.xml", 400, 20, 0},
    {"bottleneck-evacuation.xml", 200, 5, 0},
    {"bottleneck-squeeze-2.xml", 1000, 2, 0},
    {"circle-20.xml", 20, 0, 0},
    {"concentric-circles.xml", 20, 0, 0},
    {"concentric-circles_500.xml", 500, 0, 0},
    {"crossing-1.xml", 2, 0, 0},
    {"crossing-3.xml", 2, 0, 0},
    {"crossing-5.xml", 2, 0, 0},
    {"crossing-obstacle.xml", 2, 1, 0},
    {"curves.xml", 1, 6, 0},
    {"cut-across-2.xml", 6, 0, 0},
    {"doorway-two-way.xml", 2, 4, 0},
    {"fan-in.xml", 6, 0, 0},
    {"forest.xml", 500, 700, 0},
    {"free-tickets2.xml", 100, 0, 0},
    {"fun.xml", 3, 2, 0},
    {"hallway-four-way-2.xml", 400, 4, 0},
    {"hallway-four-way-open.xml", 400, 0, 0},
    {"hallway-one-way.xml", 200, 2, 0},
    {"hallway-twoway-2.xml", 800, 2, 0},
    {"not-so-simple-examplev2.xml", 120, 2, 0},
    {"oncoming-1.xml", 2, 0, 0},
    {"oncoming-3.xml", 2, 0, 0},
    {"oncoming-group-ref-alone.xml", 2, 0, 0},
    {"oncoming-obstacle.xml", 2, 1, 0},
    {"overtake-obstacle.xml", 2, 3, 0},
    {"plain-obstructed.xml", 2, 0, 0},
    {"random.xml", 4000, 4, 0},
    {"similar-direction.xml", 2, 0, 0},
    {"simple-2.xml", 1, 0, 0},
    {"simple-emitter.xml", 0, 2, 1},
    {"simple-obstacle-1.xml", 1, 1, 0},
    {"simple-obstacle-example.xml", 1, 2, 0},
    {"simple_examplev2.xml", 1, 2, 0},
    {"surprise-1.xml", 2, 1, 0},
    {"testing.xml", 3, 0, 0},
    {"wall-squeeze.xml", 3, 3, 0},
    {"more/4-way-confusion.xml", 4, 0, 0},
    {"more/circle-10.xml", 10, 0, 0},
    {"more/circle-15.xml", 15, 0, 0},
    {"more/circle-20.xml", 20, 0, 0},
    {"more/circle-obstacle-10.xml", 10, 1, 0},
    {"more/circle-obstacle-15.xml", 15, 1, 0},
    {"more/circle-obstacle-20.xml", 20, 1, 0},
    {"more/oncoming-1.xml", 2, 0, 0},
    {"more/testcase-0.xml", 20, 0, 0},
};

RunResult run(const std::string& file, Steering s, double maxSeconds = 0) {
  RunOptions o;
  o.steering = s;
  o.maxSeconds = maxSeconds;
  return runTestCase(expandTestCase(readTestCase(caseFile(file))), o);
}

const char* name(Steering s) { return s == Steering::Attention ? "attention" : "detour"; }

// Checks that hold for any run: counts as the README lists, metrics consistent with the run.
void checkRun(const Expected& e, const RunResult& r, Steering s) {
  SCOPED_TRACE(std::string(e.file) + " " + name(s));
  ASSERT_EQ(r.agents.size(), e.agents + e.emitters);
  EXPECT_EQ(r.converted.scene.objects.size(), e.obstacles);
  EXPECT_TRUE(std::isfinite(r.metrics.composite01));
  EXPECT_GT(r.frames, 0);
  EXPECT_LE(r.simulatedSeconds, r.timeLimit + 1e-9);
  int reached = 0;
  for (const AgentResult& a : r.agents) {
    reached += a.reached;
    // An agent is measured until it finishes: its time is its finishing time, else the run's.
    EXPECT_NEAR(a.metrics.time, a.reached ? a.finishTime - 0.05 : r.simulatedSeconds, 1e-6) << a.id;
    EXPECT_GE(a.metrics.energy, 0) << a.id;
  }
  EXPECT_EQ(reached, r.reached);
  // Stops at the first frame every agent is done, else at the limit.
  if (r.reached == static_cast<int>(r.agents.size()) && !r.agents.empty()) {
    double last = 0;
    for (const AgentResult& a : r.agents) last = std::max(last, a.finishTime);
    EXPECT_NEAR(r.simulatedSeconds, last, 1e-6);
  } else if (!r.stoppedEarly) {
    EXPECT_NEAR(r.simulatedSeconds, r.timeLimit - 0.05, 1e-6);
  }
}

TEST(SteersuiteRun, OneAgentWalksToItsGoalAtTheDesiredSpeedInBothModes) {
  // simple-2: one agent, one goal, nothing in the way.
  for (Steering s : {Steering::Attention, Steering::Detour}) {
    const RunResult r = run("simple-2.xml", s);
    checkRun({"simple-2.xml", 1, 0, 0}, r, s);
    ASSERT_EQ(r.reached, 1) << name(s);
    EXPECT_EQ(r.agents[0].metrics.collisions, 0) << name(s);
    // The straight line at 1.3 m/s is the least time; walking (starting, turning, stopping)
    // takes a little longer, but not twice as long.
    const Goal& g = r.converted.actors[0].goals.back();
    const glm::vec3 start = r.converted.scene.actors[0].position;
    const double straight = glm::length(glm::vec2(g.targetLocation.x - start.x, g.targetLocation.z - start.z)) / 1.3;
    EXPECT_GT(r.agents[0].finishTime, 0.9 * straight) << name(s);
    EXPECT_LT(r.agents[0].finishTime, 1.6 * straight) << name(s);
  }
}

TEST(SteersuiteRun, AnObstacleInTheWayIsWalkedRoundWithoutContactInBothModes) {
  for (Steering s : {Steering::Attention, Steering::Detour}) {
    const RunResult r = run("simple-obstacle-1.xml", s);
    checkRun({"simple-obstacle-1.xml", 1, 1, 0}, r, s);
    EXPECT_EQ(r.reached, 1) << name(s);
    EXPECT_EQ(r.agents[0].metrics.collisions, 0) << name(s);
  }
}

TEST(SteersuiteRun, TwoOncomingAgentsBothArriveInBothModes) {
  for (Steering s : {Steering::Attention, Steering::Detour}) {
    const RunResult r = run("oncoming-3.xml", s);
    checkRun({"oncoming-3.xml", 2, 0, 0}, r, s);
    EXPECT_EQ(r.reached, 2) << name(s);
  }
}

TEST(SteersuiteRun, TheIssuesTenTargetCasesReachWithNoMoreCollisionsThanDetourCrowd) {
  // Issue 11's targets: the attention-steered actors all reach their goals with no more collisions
  // (SteerSuite contact episodes) than DetourCrowd's. Before the actors' body radius was the file's
  // 0.5 m and the planner was on, 3 of the 10 met it (docs/steersuite.md).
  for (const char* f : {"oncoming-1.xml", "oncoming-3.xml", "oncoming-obstacle.xml", "crossing-1.xml", "crossing-3.xml",
                        "crossing-5.xml", "crossing-obstacle.xml", "simple-2.xml", "simple-obstacle-1.xml", "curves.xml"}) {
    const RunResult a = run(f, Steering::Attention), d = run(f, Steering::Detour);
    int ca = 0, cd = 0;
    for (const AgentResult& x : a.agents) ca += x.metrics.collisions;
    for (const AgentResult& x : d.agents) cd += x.metrics.collisions;
    EXPECT_EQ(a.reached, static_cast<int>(a.agents.size())) << f;
    EXPECT_LE(ca, cd) << f;
  }
}

TEST(SteersuiteRun, GoalSequencesAreWalkedOneGoalAtATimeInBothModes) {
  // simple-emitter: (-1, 1) then back to the start (-1, 0); simple-obstacle-example: four goals
  // round a pillar and a wall, the last its start. Handed the whole sequence at once, the attention
  // mode's walk stood still for the whole run (a route ending where it began).
  for (Steering s : {Steering::Attention, Steering::Detour}) {
    const RunResult e = run("simple-emitter.xml", s);
    ASSERT_EQ(e.agents.size(), 1u);
    EXPECT_EQ(e.agents[0].goalsReached, 2) << name(s);
    EXPECT_TRUE(e.agents[0].reached) << name(s);
    const RunResult x = run("simple-obstacle-example.xml", s);
    ASSERT_EQ(x.agents.size(), 1u);
    EXPECT_EQ(x.agents[0].goalsReached, 4) << name(s);
    EXPECT_GT(x.agents[0].metrics.energy, 0) << name(s);
  }
}

// An agent facing its goal.
std::string agentXml(const char* name, float x, float z, float gx, float gz) {
  const float l = std::max(1e-3f, std::hypot(gx - x, gz - z));
  return std::string("<agent><name>") + name + "</name><initialConditions><radius>0.5</radius><position><x>" + std::to_string(x) +
         "</x><y>0</y><z>" + std::to_string(z) + "</z></position><direction><x>" + std::to_string((gx - x) / l) +
         "</x><y>0</y><z>" + std::to_string((gz - z) / l) + "</z></direction><speed>0</speed>"
         "</initialConditions><goalSequence><seekStaticTarget><targetLocation><x>" + std::to_string(gx) + "</x><y>0</y><z>" +
         std::to_string(gz) + "</z></targetLocation><desiredSpeed>1.3</desiredSpeed></seekStaticTarget></goalSequence></agent>";
}

TEST(SteersuiteRun, AFinishedAgentIsTakenOutOfTheWayOfOthersSharingItsGoal) {
  // Two agents with one goal (as in 4-way-oncomming's groups): the first is there in about 2 s.
  // Left standing on the goal it kept the second - which must come within 0.5 m of the same point -
  // a body radius off for the rest of the run; SteerSim removes a finished agent, and so does ours.
  const std::string xml =
      "<SteerBenchTestCase><header><version>1.0</version><worldBounds><xmin>-50</xmin><xmax>50</xmax><ymin>0</ymin>"
      "<ymax>0</ymax><zmin>-50</zmin><zmax>50</zmax></worldBounds></header>" +
      agentXml("first", 8, 0, 10, 0) + agentXml("second", 0, 0.3f, 10, 0) + "</SteerBenchTestCase>";
  const ExpandedCase c = expandTestCase(parseTestCase(xml, "shared-goal.xml"));
  for (Steering s : {Steering::Attention, Steering::Detour}) {
    RunOptions o;
    o.steering = s;
    const RunResult r = runTestCase(c, o);
    ASSERT_EQ(r.agents.size(), 2u);
    EXPECT_TRUE(r.agents[0].reached) << name(s);
    EXPECT_TRUE(r.agents[1].reached) << name(s);
    EXPECT_LT(r.agents[0].finishTime, r.agents[1].finishTime) << name(s);
    EXPECT_LT(r.agents[1].finishTime, 15.0) << name(s);  // 10 m at 1.3 m/s, and no waiting
    EXPECT_EQ(r.agents[1].metrics.collisions, 0) << name(s);
  }
}

TEST(SteersuiteRun, CrowdSteeringTakesACircleOfTwelveAcrossWithNoMoreContactsThanDetourCrowd) {
  // Twelve agents on a 6 m circle, each going to the opposite point: they all meet in the middle.
  // Judged one obstacle at a time they gridlocked there (1 of 12 across by the limit); with crowd
  // steering (the attention mode's default) all cross, with fewer contacts than DetourCrowd's.
  std::string xml =
      "<SteerBenchTestCase><header><version>1.0</version><worldBounds><xmin>-50</xmin><xmax>50</xmax><ymin>0</ymin>"
      "<ymax>0</ymax><zmin>-50</zmin><zmax>50</zmax></worldBounds></header>";
  for (int k = 0; k < 12; ++k) {
    const float a = static_cast<float>(k) * 3.14159265f / 6.0f, x = 6.0f * std::cos(a), z = 6.0f * std::sin(a);
    xml += agentXml(("a" + std::to_string(k)).c_str(), x, z, -x, -z);
  }
  xml += "</SteerBenchTestCase>";
  const ExpandedCase c = expandTestCase(parseTestCase(xml, "circle-12.xml"));
  auto contacts = [](const RunResult& r) {
    int n = 0;
    for (const AgentResult& a : r.agents) n += a.metrics.collisions;
    return n;
  };
  RunOptions o;
  const RunResult crowd = runTestCase(c, o);
  o.crowd = false;
  const RunResult single = runTestCase(c, o);
  o.steering = Steering::Detour;
  const RunResult detour = runTestCase(c, o);
  EXPECT_EQ(crowd.reached, 12);
  EXPECT_LE(contacts(crowd), contacts(detour));
  EXPECT_LT(single.reached, crowd.reached);
}

TEST(SteersuiteRun, ARadiusOrSpeedTheActorsCannotTakeIsNoted) {
  // A 3 m disc wanting 20 m/s: the body is 2 m (body_radius's limit) and the walk at most four
  // times its clip's speed; the run says so rather than changing the case silently.
  const std::string xml =
      "<SteerBenchTestCase><header><version>1.0</version><worldBounds><xmin>-50</xmin><xmax>50</xmax><ymin>0</ymin>"
      "<ymax>0</ymax><zmin>-50</zmin><zmax>50</zmax></worldBounds></header>"
      "<agent><name>big</name><initialConditions><radius>3</radius><position><x>0</x><y>0</y><z>0</z></position>"
      "<direction><x>1</x><y>0</y><z>0</z></direction><speed>0</speed></initialConditions><goalSequence><seekStaticTarget>"
      "<targetLocation><x>10</x><y>0</y><z>0</z></targetLocation><desiredSpeed>20</desiredSpeed></seekStaticTarget>"
      "</goalSequence></agent></SteerBenchTestCase>";
  RunOptions o;
  o.maxSeconds = 0.5;
  const RunResult r = runTestCase(expandTestCase(parseTestCase(xml, "big.xml")), o);
  ASSERT_EQ(r.notes.size(), 2u);
  EXPECT_NE(r.notes[0].find("agent0: radius 3 m is outside walking.body_radius's 0.05..2 m; its body uses 2 m"), std::string::npos)
      << r.notes[0];
  EXPECT_NE(r.notes[1].find("agent0: desired speed 20 m/s"), std::string::npos) << r.notes[1];
  EXPECT_NE(r.notes[1].find("outside 0.25..4"), std::string::npos) << r.notes[1];
  // A public case within both: no notes.
  EXPECT_TRUE(run("simple-2.xml", Steering::Attention, 0.5).notes.empty());
}

TEST(SteersuiteRun, ATimeCutStopsTheRunAndCountsAgentsStillGoing) {
  const RunResult r = run("crossing-1.xml", Steering::Attention, 3.0);
  checkRun({"crossing-1.xml", 2, 0, 0}, r, Steering::Attention);
  EXPECT_TRUE(r.stoppedEarly);
  EXPECT_EQ(r.reached, 0);
  EXPECT_NEAR(r.simulatedSeconds, 3.0, 1e-6);
  for (const AgentResult& a : r.agents) EXPECT_NEAR(a.metrics.time, 3.0, 1e-6) << a.id;
}

TEST(SteersuiteRun, EveryPublicCaseRunsInBothModes) {
  if (!full()) GTEST_SKIP() << "GEPPETTO_FULL=1 runs every public case in both modes (hours)";
  for (const Expected& e : kPublic)
    for (Steering s : {Steering::Attention, Steering::Detour}) checkRun(e, run(e.file, s), s);
}

TEST(SteersuiteRun, SmallPublicCasesRunInBothModes) {
  // The CI size: a few seconds of each two- and three-agent case, both modes.
  for (const char* f : {"3-squeeze.xml", "crossing-obstacle.xml", "doorway-two-way.xml"}) {
    const Expected* e = nullptr;
    for (const Expected& x : kPublic)
      if (std::string(x.file) == f) e = &x;
    ASSERT_NE(e, nullptr);
    for (Steering s : {Steering::Attention, Steering::Detour}) checkRun(*e, run(f, s, 4.0), s);
  }
}

}  // namespace
