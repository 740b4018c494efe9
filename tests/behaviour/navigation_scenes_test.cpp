// The navigation scenes of issue 6 (assets/scenes/nav_*.json), each checked over its dump the way a
// viewer would judge the animation: who deviates to which side, who speeds up or stops, whether
// anyone bumps, whether they arrive - and, in every scene, that attention came first.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "navigation_test_util.h"

namespace gp {
namespace {
using navtest::events;
using navtest::rootOf;

void expectAttentionFirst(const std::vector<nlohmann::json>& recs, const std::string& where) {
  for (const std::string& v : navtest::attentionFirstViolations(recs)) ADD_FAILURE() << where << ": " << v;
}

// Scene 1: a tall obstacle just left of the path: round it on the right, no bump, arrives.
TEST(NavigationScenes, TallObstacleWalkedAroundOnTheShorterSide) {
  Simulation sim(navtest::sceneFile("nav_tall_obstacle.json"));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(navtest::bumps(recs), 0);
  const auto around = events(recs, "walk_around", "anna");
  ASSERT_GE(around.size(), 1u) << "no walk_around event";
  EXPECT_EQ(around[0].event["object"], "pillar");
  // Where she passes the pillar (z = 6) she is on its right (-x), clear of its right edge (-0.25).
  float xAtPillar = 0;
  for (const auto& r : recs)
    if (rootOf(r, "anna").z >= 6.0f) {
      xAtPillar = rootOf(r, "anna").x;
      break;
    }
  EXPECT_LT(xAtPillar, -0.25f - 0.2f) << "she should pass right of the pillar";
  const glm::vec3 end = rootOf(recs.back(), "anna");
  EXPECT_NEAR(end.z, 12.0f, 0.5f);
  EXPECT_NEAR(end.x, 0.0f, 0.5f);
  EXPECT_TRUE(recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>());
  expectAttentionFirst(recs, "scene 1");
}

// Scene 3: two actors head on, over 20 seeds: both deviate, nobody bumps.
TEST(NavigationScenes, HeadOnBothDeviateWithoutBumpingOverTwentySeeds) {
  SceneDescription s = navtest::sceneFile("nav_head_on.json");
  int bothDeviated = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Simulation sim(s, SimulationOptions{.seed = seed});
    const auto recs = navtest::run(sim);
    EXPECT_EQ(navtest::bumps(recs), 0) << "seed " << seed;
    float devA = 0, devB = 0;
    for (const auto& r : recs) {
      devA = std::max(devA, std::fabs(rootOf(r, "anna").x));
      devB = std::max(devB, std::fabs(rootOf(r, "bob").x));
    }
    // The walk's own sway is under 2 cm: 10 cm off the straight line is a deviation.
    if (devA > 0.1f && devB > 0.1f) ++bothDeviated;
    else ADD_FAILURE() << "seed " << seed << ": deviations " << devA << " and " << devB;
    EXPECT_NEAR(rootOf(recs.back(), "anna").z, 14.0f, 0.6f) << "seed " << seed;
    EXPECT_NEAR(rootOf(recs.back(), "bob").z, 0.0f, 0.6f) << "seed " << seed;
    expectAttentionFirst(recs, "scene 3 seed " + std::to_string(seed));
  }
  EXPECT_EQ(bothDeviated, 20);
}

// Scene 4: side on, seen early: speeds up and passes in front of the trolley.
TEST(NavigationScenes, SideOnEarlySpeedsUpAndPassesInFront) {
  Simulation sim(navtest::sceneFile("nav_side_on_early.json"));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(navtest::bumps(recs), 0);
  const auto up = events(recs, "speed_up_for", "anna");
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up[0].event["object"], "trolley");
  EXPECT_TRUE(events(recs, "stop_for", "anna").empty());
  // Faster than her normal walk while speeding, and past the trolley's line (z = 9) before it
  // reaches her path (x = 0, at t = 9 s).
  const size_t f9 = static_cast<size_t>(9.0 * 25);
  EXPECT_GT(rootOf(recs[f9], "anna").z, 9.0f + 0.8f) << "she should be across its line when it arrives";
  // Mean speeds over whole steps: while speeding (1-5 s) and after the trolley has passed (7.5-11 s).
  auto meanSpeed = [&](double t0, double t1) {
    return (rootOf(recs[static_cast<size_t>(t1 * 25)], "anna").z - rootOf(recs[static_cast<size_t>(t0 * 25)], "anna").z) / (t1 - t0);
  };
  EXPECT_GT(meanSpeed(1, 5), 1.3 * meanSpeed(7.5, 11));
  expectAttentionFirst(recs, "scene 4");
}

// Scene 5: side on, seen late: carries on, stops, watches it pass, walks on.
TEST(NavigationScenes, SideOnLateStopsTracksAndResumes) {
  Simulation sim(navtest::sceneFile("nav_side_on_late.json"));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(navtest::bumps(recs), 0);
  EXPECT_TRUE(events(recs, "speed_up_for", "anna").empty());
  const auto stop = events(recs, "stop_for", "anna");
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_EQ(stop[0].event["object"], "trolley");
  const auto resume = events(recs, "resume", "anna");
  ASSERT_EQ(resume.size(), 1u);
  ASSERT_GT(resume[0].frame, stop[0].frame);
  // Standing still for part of the stop, and looking at the trolley most of the time in between.
  int still = 0, tracking = 0;
  for (int f = stop[0].frame; f < resume[0].frame; ++f) {
    const auto& a = recs[static_cast<size_t>(f)]["actors"]["anna"];
    if (a["speed"].get<double>() < 0.05) ++still;
    if (navtest::focusObject(recs[static_cast<size_t>(f)], "anna") == "trolley") ++tracking;
  }
  const int span = resume[0].frame - stop[0].frame;
  EXPECT_GT(still, 5);
  EXPECT_GT(tracking, span / 2) << "frames looking at the trolley while stopped";
  EXPECT_NEAR(rootOf(recs.back(), "anna").z, 14.0f, 0.6f);
  expectAttentionFirst(recs, "scene 5");
}

}  // namespace
}  // namespace gp
