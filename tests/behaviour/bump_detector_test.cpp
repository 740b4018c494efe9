// The bump detector and stepping over (issue 6): the body cylinder of an actor stepping over a low
// obstacle overlaps it by design, so the object being stepped over is judged by the feet instead -
// a clean step over is no bump, a foot landing on the obstacle during the step over still is.
#include <gtest/gtest.h>

#include "navigation_test_util.h"

namespace gp {
namespace {

int umbrellaBumps(const std::vector<nlohmann::json>& recs, int* whileSteppingOver) {
  int n = 0;
  *whileSteppingOver = 0;
  for (const auto& r : recs)
    for (const auto& e : r["events"])
      if (e.value("type", "") == "bump" && e.value("object", "") == "umbrella") {
        ++n;
        if (r["actors"]["anna"]["state"] == "stepping_over") ++*whileSteppingOver;
      }
  return n;
}

// Scene 2 (nav_step_over.json): the umbrella is stepped over with the thesis's clearances. The
// detector before this fix reported one bump here (the body cylinder over the 8 cm box).
TEST(BumpDetector, SteppingOverIsNotABump) {
  Simulation sim(navtest::sceneFile("nav_step_over.json"));
  const auto recs = navtest::run(sim);
  ASSERT_FALSE(navtest::events(recs, "step_over", "anna").empty());
  int during = 0;
  EXPECT_EQ(umbrellaBumps(recs, &during), 0);
  EXPECT_EQ(navtest::bumps(recs), 0);
}

// The same walk, but the umbrella is slid 0.55 m towards her after the step over was planned (at
// 4.6-4.8 s; she reaches it at about 5.2 s): the planned take-off of the trail foot is now on it.
// A foot on the obstacle is a bump although a step over of it is in progress - a detector that
// simply ignored the object being stepped over would report none.
TEST(BumpDetector, AFootOnTheObstacleDuringAStepOverIsABump) {
  Simulation sim(navtest::sceneFile("nav_step_over.json"));
  PhysicalObject* umbrella = sim.world().find("umbrella");
  ASSERT_NE(umbrella, nullptr);
  umbrella->position.setKey(115, {0, 0, 6});
  umbrella->position.setKey(120, {0, 0, 5.45f});
  const auto recs = navtest::run(sim);
  ASSERT_FALSE(navtest::events(recs, "step_over", "anna").empty());
  int during = 0;
  EXPECT_GE(umbrellaBumps(recs, &during), 1);
  EXPECT_GE(during, 1) << "the bump should be reported while the step over is in progress";
}

// (The body cylinder against every other object, and against this one outside a step over, is
// Bumps.OneEventPerContactEpisode in simulation_world_test.cpp.)

}  // namespace
}  // namespace gp
