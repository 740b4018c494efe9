// Ball catching (thesis 3.5.2) as a point-fielder simulation: the projectile, the LOT and
// Chapman/Tresilian strategies, statistics over random launches with fixed seeds.
// CI size: 200 launches per statistic; GEPPETTO_FULL=1 runs 1,000.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "agents/random.h"
#include "comms/error.h"
#include "world/vision/ball_catching.h"

using namespace gp::vision;

namespace {

constexpr float kEyeHeight = 1.6f;

int launches() {
  const char* full = std::getenv("GEPPETTO_FULL");
  return full && std::string(full) == "1" ? 1000 : 200;
}

// Deterministic draws for the tests: the kernel's keyed mix with a fixed seed per statistic.
struct Draws {
  uint64_t seed, draw = 0;
  double next() { return gp::unitDouble(gp::keyedRandom(seed, gp::nameKey("vision_catch_test"), 0, 0, draw++)); }
  std::array<double, 5> five() { return {next(), next(), next(), next(), next()}; }
};

CatchParams lot() { return CatchParams{}; }
CatchParams chapman() {
  CatchParams p;
  p.strategy = CatchStrategy::ChapmanTresilian;
  return p;
}

struct Stats {
  int n = 0, caught = 0, turnedBack = 0;
  std::vector<float> approach;
};

// `drag` < 0 draws a drag constant in [0.001, 0.01] for each launch.
Stats run(uint64_t seed, float drag, const CatchParams& params, int n) {
  Draws d{seed};
  Stats s;
  for (int i = 0; i < n; ++i) {
    const float rho = drag < 0.0f ? static_cast<float>(0.001 + 0.009 * d.next()) : drag;
    const CatchScenario sc = catchScenario(d.five(), rho, kEyeHeight);
    EXPECT_LE(glm::length(glm::vec2(sc.fielderStart.x - sc.landing.x, sc.fielderStart.z - sc.landing.z)), 25.0f + 1e-3f);
    const CatchResult r = simulateCatch(sc.launch, sc.fielderStart, params);
    EXPECT_TRUE(std::isfinite(r.closestApproach) && std::isfinite(r.minDistance) && std::isfinite(r.turnBack) &&
                std::isfinite(r.peakSpeed) && std::isfinite(r.requiredSpeed));
    for (const CatchSample& c : r.path) EXPECT_TRUE(std::isfinite(c.fielder.x + c.fielder.z + c.fielderVelocity.x + c.fielderVelocity.z));
    ++s.n;
    s.caught += r.closestApproach <= 0.5f;
    s.turnedBack += r.turnBack > 0.5f;
    s.approach.push_back(r.closestApproach);
  }
  return s;
}

}  // namespace

TEST(VisionProjectile, FollowsTheClosedFormWithoutDragAndSlowsWithIt) {
  const Launch l{glm::vec3(0, 1.5f, 30), 22.0f, 50.0f, 180.0f, 0.0f, 9.81f};
  BallState s{l.from, launchVelocity(l)};
  for (int i = 1; i <= 400; ++i) {
    s = stepProjectile(s, 0.01f, l.drag, l.gravity);
    EXPECT_LT(glm::length(s.position - dragFreePosition(l, i * 0.01f)), 1e-3f);
  }
  // The example ball flies towards -z.
  EXPECT_LT(launchVelocity(l).z, -14.0f);
  const auto free = descendingCrossing(l, kEyeHeight);
  ASSERT_TRUE(free.has_value());
  // Analytic: 1.5 + v_y t - g t^2 / 2 = 1.6.
  const float vy = 22.0f * std::sin(glm::radians(50.0f));
  const float t = (vy + std::sqrt(vy * vy - 2.0f * 9.81f * 0.1f)) / 9.81f;
  EXPECT_NEAR(free->time, t, 1e-3f);
  Launch dragged = l;
  dragged.drag = 0.01f;
  const auto slow = descendingCrossing(dragged, kEyeHeight);
  ASSERT_TRUE(slow.has_value());
  EXPECT_LT(30.0f - slow->position.z, 0.8f * (30.0f - free->position.z));  // drag shortens the flight
  EXPECT_NEAR(glm::length(projectileAcceleration(glm::vec3(10, 0, 0), 0.01f, 9.81f) - glm::vec3(-1.0f, -9.81f, 0)), 0.0f, 1e-5f);
}

TEST(VisionCatch, LotBringsTheEyeToTheBallWithoutDrag) {
  const int n = launches();
  const Stats s = run(1, 0.0f, lot(), n);
  EXPECT_GE(s.caught, (9 * n + 9) / 10) << s.caught << " of " << n;
  RecordProperty("lot_caught_no_drag", s.caught);
}

TEST(VisionCatch, LotBringsTheEyeToTheBallWithDrag) {
  const int n = launches();
  for (const float drag : {-1.0f, 0.001f, 0.01f}) {
    const Stats s = run(2, drag, lot(), n);
    EXPECT_GE(s.caught, (8 * n + 9) / 10) << "drag " << drag << ": " << s.caught << " of " << n;
  }
}

TEST(VisionCatch, LotKeepsTheOpticalTrajectoryLinear) {
  // What makes it the LOT strategy: until the last moments, tan psi and tan alpha (against the
  // reference direction) rise in proportion to time, so the ball's image moves in a straight line.
  Draws d{3};
  std::vector<float> devPsi, devAlpha;
  for (int i = 0; i < 100; ++i) {
    const CatchScenario sc = catchScenario(d.five(), 0.005f, kEyeHeight);
    const CatchResult r = simulateCatch(sc.launch, sc.fielderStart, lot());
    auto at = [&](float t) {
      return *std::find_if(r.path.begin(), r.path.end(), [&](const CatchSample& c) { return c.time >= t - 1e-6f; });
    };
    const CatchSample e = at(r.engageTime);
    const glm::vec2 ref = glm::normalize(glm::vec2(e.ball.x - e.fielder.x, e.ball.z - e.fielder.z)), side(ref.y, -ref.x);
    auto tans = [&](const CatchSample& c) {
      const glm::vec2 h(c.ball.x - c.fielder.x, c.ball.z - c.fielder.z);
      return glm::vec2((c.ball.y - kEyeHeight) / glm::length(h), glm::dot(h, side) / glm::dot(h, ref));
    };
    const float tEnd = r.crossingTime - 0.5f;
    const CatchSample last = at(tEnd);
    const glm::vec2 t0 = tans(e), t1 = tans(last);
    const glm::vec2 slope = (t1 - t0) / (last.time - e.time);
    float mp = 0.0f, ma = 0.0f;
    for (const CatchSample& c : r.path) {
      if (c.time < e.time || c.time > last.time) continue;
      const glm::vec2 off = tans(c) - t0 - slope * (c.time - e.time);
      mp = std::max(mp, std::abs(off.x) / std::abs(t1.x - t0.x));
      ma = std::max(ma, std::abs(off.y) / (std::abs(t1.x - t0.x) + std::abs(t1.y - t0.y)));
    }
    devPsi.push_back(mp);
    devAlpha.push_back(ma);
  }
  std::sort(devPsi.begin(), devPsi.end());
  std::sort(devAlpha.begin(), devAlpha.end());
  // Measured (seed 3): tan psi within 2 % and tan alpha within 3 % of a straight line in 90 %.
  EXPECT_LT(devPsi[89], 0.05f);
  EXPECT_LT(devAlpha[89], 0.06f);
}

TEST(VisionCatch, AMaximumSpeedBelowWhatTheLaunchNeedsMakesItMissAndSaySo) {
  Draws d{4};
  int limitedCaught = 0, roomyCaught = 0;
  for (int i = 0; i < 40; ++i) {
    const CatchScenario sc = catchScenario(d.five(), 0.0f, kEyeHeight);
    const CatchResult free = simulateCatch(sc.launch, sc.fielderStart, lot());
    const float distance = glm::length(glm::vec2(sc.fielderStart.x - sc.landing.x, sc.fielderStart.z - sc.landing.z));
    if (distance < 3.0f) continue;  // too close to need any speed
    const float needed = distance / (free.crossingTime - free.engageTime);
    CatchParams slow = lot();
    slow.maxSpeed = 0.5f * needed;
    const CatchResult r = simulateCatch(sc.launch, sc.fielderStart, slow);
    EXPECT_EQ(r.outcome, CatchOutcome::Missed);
    EXPECT_TRUE(r.speedLimited());
    EXPECT_GT(r.closestApproach, 0.5f);
    EXPECT_LE(r.peakSpeed, *slow.maxSpeed * 1.0001f);
    EXPECT_NE(r.summary().find("missed"), std::string::npos);
    EXPECT_NE(r.summary().find("speed limit"), std::string::npos) << r.summary();
    limitedCaught += r.caught();
    CatchParams roomy = lot();
    roomy.maxSpeed = 2.0f * needed;
    roomyCaught += simulateCatch(sc.launch, sc.fielderStart, roomy).caught();
    if (i == 0) RecordProperty("example_miss", r.summary());
  }
  EXPECT_EQ(limitedCaught, 0);
  EXPECT_GE(roomyCaught, 25) << "a limit twice the straight-run speed should rarely stop a catch";
}

TEST(VisionCatch, ChapmanPathsTurnBackAndLotPathsDoNot) {
  // Turn-back: running at least 0.5 m towards the ball's launch point and then at least 0.5 m
  // back (turnBackDistance > 0.5 m). The thesis: Chapman's "curve always turns back"; the LOT's
  // curves "do not show the problem of the fielder having to backtrack".
  const int n = launches();
  const Stats c = run(5, 0.0f, chapman(), n);
  const Stats l = run(5, 0.0f, lot(), n);
  EXPECT_GE(c.turnedBack, 3 * n / 4) << c.turnedBack << " of " << n;
  EXPECT_LE(l.turnedBack, n / 20) << l.turnedBack << " of " << n;
  // And the Chapman fielder, unlike the LOT one, mostly fails to meet the ball.
  EXPECT_LT(c.caught, n / 4);
  RecordProperty("chapman_turned_back", c.turnedBack);
  RecordProperty("chapman_caught", c.caught);
}

TEST(VisionCatch, TurnBackDistanceMeasuresAReversal) {
  auto path = [](std::vector<float> zs) {
    std::vector<CatchSample> p;
    for (size_t i = 0; i < zs.size(); ++i) p.push_back({static_cast<float>(i), glm::vec3(0), glm::vec3(0, 0, zs[i]), glm::vec3(0)});
    return p;
  };
  const glm::vec3 ahead(0, 1, 50);
  EXPECT_FLOAT_EQ(turnBackDistance(path({0, 1, 2, 3, 2.5f, 2}), ahead), 1.0f);  // 3 forward, 1 back
  EXPECT_FLOAT_EQ(turnBackDistance(path({0, 1, 3, 1, 2}), ahead), 2.0f);
  EXPECT_FLOAT_EQ(turnBackDistance(path({0, -1, -2, -3}), ahead), 0.0f);        // straight back
  EXPECT_FLOAT_EQ(turnBackDistance(path({0, 1, 2, 3}), ahead), 0.0f);           // straight on
  EXPECT_FLOAT_EQ(turnBackDistance(path({0, 0.5f, -4}), ahead), 0.5f);          // a little forward, far back
}

TEST(VisionCatch, ABallThatNeverRisesAboveTheEyeIsReported) {
  const Launch low{glm::vec3(0, 1.0f, 0), 10.0f, -5.0f, 0.0f, 0.0f, 9.81f};
  const CatchResult r = simulateCatch(low, glm::vec3(0, 0, 10), lot());
  EXPECT_EQ(r.outcome, CatchOutcome::NeverAboveEye);
  EXPECT_FALSE(r.caught());
  EXPECT_TRUE(std::isfinite(r.minDistance));
  EXPECT_NE(r.summary().find("never_above_eye"), std::string::npos);
}

TEST(VisionCatch, ABallStraightOverheadStaysFinite) {
  // Launched vertically from where the fielder stands: zero horizontal distance throughout.
  const Launch up{glm::vec3(0, 1.0f, 0), 15.0f, 90.0f, 0.0f, 0.0f, 9.81f};
  for (const CatchParams& p : {lot(), chapman()}) {
    const CatchResult r = simulateCatch(up, glm::vec3(0), p);
    EXPECT_TRUE(std::isfinite(r.closestApproach));
    for (const CatchSample& c : r.path) ASSERT_TRUE(std::isfinite(c.fielder.x) && std::isfinite(c.fielder.z));
  }
  const OpticalState o = opticalState(BallObservation{glm::vec3(0, 5, 0), glm::vec3(0, 3, 0), glm::vec3(0, -9.81f, 0)},
                                      glm::vec3(0, 1.6f, 0), glm::vec3(0));
  EXPECT_TRUE(std::isfinite(o.tanPsi) && std::isfinite(o.dTanPsi) && std::isfinite(o.dAlphaDeg));
}

TEST(VisionCatch, BadInputIsRejected) {
  const Launch ok{glm::vec3(0, 1, 0), 20.0f, 45.0f, 0.0f, 0.0f, 9.81f};
  EXPECT_THROW(simulateCatch(ok, glm::vec3(NAN, 0, 0), lot()), gp::Error);
  Launch bad = ok;
  bad.drag = 2.0f;
  EXPECT_THROW(simulateCatch(bad, glm::vec3(0, 0, 30), lot()), gp::Error);
  bad = ok;
  bad.speed = 0.0f;
  EXPECT_THROW(simulateCatch(bad, glm::vec3(0, 0, 30), lot()), gp::Error);
  CatchParams p = lot();
  p.maxSpeed = -1.0f;
  EXPECT_THROW(simulateCatch(ok, glm::vec3(0, 0, 30), p), gp::Error);
  p = lot();
  p.lot.lookahead = 0.0f;
  EXPECT_THROW(simulateCatch(ok, glm::vec3(0, 0, 30), p), gp::Error);
  EXPECT_THROW(LotFielder(NAN), gp::Error);
  EXPECT_THROW(ChapmanFielder(1.6f, ChapmanParams{200.0f, 0.0f}), gp::Error);
}
