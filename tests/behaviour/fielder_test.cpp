// The LOT fielder on the mannequin (thesis 3.5.2, Figures 3.13-3.17; issue 6 scene 9): over
// fixed-seed launches within its reach the mannequin's eyes come within 0.5 m of the ball as it
// falls through eye height in at least 80 % of them; with a maximum walking speed, launches that
// need more than that speed are missed. CI size by default, the 50 launches with
// GEPPETTO_FULL=1.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "agents/navigation/fielder.h"
#include "agents/random.h"
#include "walk_test_util.h"

namespace gp {
namespace {

int launches() { return std::getenv("GEPPETTO_FULL") ? 50 : 12; }

vision::CatchScenario scenario(int i, float eyeHeight) {
  std::array<double, 5> u;
  for (int k = 0; k < 5; ++k) u[static_cast<size_t>(k)] = unitDouble(keyedRandom(11, nameKey("fielder"), nameKey("launch"), i, k));
  vision::ScenarioRanges r;
  r.minSpeed = 11.0f;
  r.maxSpeed = 16.0f;
  r.minElevationDeg = 50.0f;
  r.maxElevationDeg = 70.0f;
  r.maxLandingDistance = 6.0f;
  r.minLaunchDistance = 6.0f;
  return vision::catchScenario(u, 0.0f, eyeHeight, r);
}

PlanarFrame facingLaunch(const vision::CatchScenario& s) {
  const glm::vec2 p(s.fielderStart.x, s.fielderStart.z), b(s.launch.from.x, s.launch.from.z);
  return {p, yawOf(b - p)};
}

std::shared_ptr<const WalkCycle> cycle() { return std::make_shared<WalkCycle>(walktest::walkCycle(walktest::kWalks[0])); }

TEST(Fielder, CatchesLaunchesWithinReach) {
  const auto c = cycle();
  const MannequinFielder probe(c, {});
  const int n = launches();
  int caught = 0, within = 0;
  double worst = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    const vision::CatchScenario s = scenario(i, probe.eyeHeight());
    const MannequinCatchResult r = simulateMannequinCatch(c, s.launch, facingLaunch(s));
    ASSERT_NE(r.outcome, vision::CatchOutcome::NeverAboveEye) << i;
    if (r.requiredSpeed > 0.8f * probe.speedLimit()) continue;  // not within reach
    ++within;
    caught += r.caught() ? 1 : 0;
    worst = std::max(worst, static_cast<double>(r.closestApproach));
    std::printf("launch %2d: needs %.2f m/s, ran at up to %.2f, eye %.2f m from the ball at eye height: %s\n", i,
                r.requiredSpeed, r.peakSpeed, r.closestApproach, r.caught() ? "caught" : "missed");
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d of %d within reach caught (%d launches, %.2f s)\n", caught, within, n, s);
  ASSERT_GE(within, n * 3 / 4);
  EXPECT_GE(caught, (within * 8 + 9) / 10);
}

TEST(Fielder, LaunchesBeyondTheMaximumSpeedAreMissed) {
  const auto c = cycle();
  FielderParams slow;
  slow.maxSpeed = 0.8f;  // m/s: a slow walker
  const MannequinFielder probe(c, {}, slow);
  EXPECT_FLOAT_EQ(probe.speedLimit(), 0.8f);
  const int n = launches();
  int beyond = 0, missedBeyond = 0, fast = 0, caughtFast = 0;
  for (int i = 0; i < n; ++i) {
    const vision::CatchScenario s = scenario(i, probe.eyeHeight());
    const MannequinCatchResult r = simulateMannequinCatch(c, s.launch, facingLaunch(s), slow);
    const MannequinCatchResult free = simulateMannequinCatch(c, s.launch, facingLaunch(s));
    if (r.requiredSpeed > 1.5f * slow.maxSpeed) {
      ++beyond;
      missedBeyond += r.caught() ? 0 : 1;
      // The same launch without the limit is caught: the limit is what made it a miss.
      if (free.caught()) ++fast, caughtFast += r.caught() ? 1 : 0;
    }
  }
  std::printf("%d launches need more than 1.5 x 0.8 m/s; %d of them missed at 0.8 m/s\n", beyond, missedBeyond);
  ASSERT_GE(beyond, 3);
  EXPECT_EQ(missedBeyond, beyond);
  EXPECT_GE(fast, beyond / 2);
  EXPECT_EQ(caughtFast, 0);
}

TEST(Fielder, StandsStillUntilTheBallIsAboveTheEye) {
  const auto c = cycle();
  MannequinFielder f(c, {{0, 0}, 0});
  const vision::BallObservation low{{0, 1.0f, 10}, {0, 5, -5}, {0, -9.81f, 0}};
  WalkFrame fr;
  for (int i = 0; i < 30; ++i) f.advance(low, 1.0f / 60, fr);
  EXPECT_FALSE(f.engaged());
  EXPECT_FALSE(fr.walking);
  EXPECT_NEAR(glm::length(f.generator().body().p), 0.0f, 1e-4f);
  EXPECT_GT(f.eyeHeight(), 1.4f);
  EXPECT_LT(f.eyeHeight(), 1.8f);
}

}  // namespace
}  // namespace gp
