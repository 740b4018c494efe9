// The LOT fielder on the mannequin (thesis 3.5.2, Figures 3.13-3.17; issue 6 scene 9): over
// fixed-seed launches within its reach the mannequin's eyes come within 0.5 m of the ball as it
// falls through eye height in at least 80 % of them; with a maximum walking speed, launches that
// need more than that speed are missed. CI size by default, the 50 launches with
// GEPPETTO_FULL=1.
#include <gtest/gtest.h>

#include <string>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "agents/navigation/fielder.h"
#include "agents/random.h"
#include "navigation_test_util.h"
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

// Scene 9 in a scene (assets/scenes/nav_fielder.json): the navigation agent fields the ball on the
// mannequin. Over the scene's launch and others made from it (the launch turned and its speed
// changed; CI 5 launches, the 50 with GEPPETTO_FULL=1): in at least 80 % of them the eyes
// (the dump's head effector) come within 0.5 m of the ball as it falls through their height, and
// in every one the gaze tracks the ball
// throughout - from the frame after the launch (an immediate request is served on the next frame)
// to that moment the attention focus is the ball in at least 95 % of frames, and, while the ball is
// farther than 0.5 m from the eyes, the gaze ray (gaze_dir from the head effector) points within
// 5 degrees of it in at least 95 % of frames and never more than 15 degrees away.
TEST(Fielder, SceneTheGazeTracksTheBallToTheCatch) {
  const SceneDescription base = navtest::sceneFile("nav_fielder.json");
  const char* fullEnv = std::getenv("GEPPETTO_FULL");
  const int n = fullEnv && std::string(fullEnv) == "1" ? 50 : 5;
  int caught = 0;
  for (int i = 0; i < n; ++i) {
    // Launches within his reach: turned by -4..4 degrees and 0..1.35 m/s faster (landing from
    // about 4 m in front of him to about his feet), in a grid of 5 x 10.
    SceneDescription s = base;
    auto& b = *s.objects[0].ballistic;
    b.azimuth += 2.0 * (i % 5 - 2);  // deg
    b.speed += 0.15 * (i / 5);       // m/s
    Simulation sim(s);
    const auto recs = navtest::run(sim);
    auto vec = [](const nlohmann::json& a) { return glm::vec3(a[0].get<float>(), a[1].get<float>(), a[2].get<float>()); };
    auto ballAt = [&](size_t f) { return vec(recs[f]["objects"]["ball"]["position"]); };
    auto eyeAt = [&](size_t f) { return vec(recs[f]["actors"]["fred"]["effectors"]["head"]); };
    size_t launch = 0, cross = 0;
    for (size_t f = 1; f < recs.size() && !launch; ++f)
      if (glm::length(ballAt(f) - ballAt(f - 1)) > 0.01f) launch = f;
    ASSERT_GT(launch, 0u) << "launch " << i;
    bool above = false;
    float miss = 1e9f;
    for (size_t f = launch; f < recs.size() && !cross; ++f) {
      above = above || ballAt(f).y > eyeAt(f).y;
      if (above && f > launch && ballAt(f - 1).y >= eyeAt(f - 1).y && ballAt(f).y < eyeAt(f).y) {
        cross = f;
        const float a0 = ballAt(f - 1).y - eyeAt(f - 1).y, a1 = ballAt(f).y - eyeAt(f).y;
        const float a = a0 / std::max(1e-6f, a0 - a1);
        miss = glm::length(glm::mix(ballAt(f - 1), ballAt(f), a) - glm::mix(eyeAt(f - 1), eyeAt(f), a));
      }
    }
    ASSERT_GT(cross, launch) << "launch " << i << ": the ball never came down through the eyes' height";
    int onBall = 0, aimed = 0, frames = 0, far = 0;
    float worst = 0;
    glm::vec3 worstRel(0.0f);
    int worstFrame = 0;
    // Up to the last frame before it falls through eye height (at frame `cross` it is already
    // below the eyes, often behind the head, where no gaze can follow).
    for (size_t f = launch + 1; f < cross; ++f) {
      ++frames;
      onBall += navtest::focusObject(recs[f], "fred") == "ball";
      const glm::vec3 g = vec(recs[f]["actors"]["fred"]["gaze_dir"]);
      const glm::vec3 to = glm::normalize(ballAt(f) - eyeAt(f));
      const float deg = glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(g), to), -1.0f, 1.0f)));
      // Within the catch radius the direction to the ball is no longer a thing to aim at.
      if (glm::length(ballAt(f) - eyeAt(f)) <= 0.5f) continue;
      ++far;
      aimed += deg <= 5.0f;
      if (deg > worst) {
        worst = deg;
        worstRel = ballAt(f) - eyeAt(f);
        worstFrame = static_cast<int>(f);
      }
    }
    std::printf("launch %d: eyes %.2f m from the ball at eye height; focus on the ball %d/%d frames, gaze within 5 deg "
                "%d/%d frames beyond 0.5 m (worst %.1f deg, frame %d of %d, ball - eyes %.2f %.2f %.2f)\n", i, miss, onBall, frames,
                aimed, far, worst, worstFrame, static_cast<int>(cross), worstRel.x, worstRel.y, worstRel.z);
    caught += miss <= 0.5f;
    EXPECT_GE(onBall * 100, frames * 95) << "launch " << i << ": the focus left the ball";
    EXPECT_GE(aimed * 100, far * 95) << "launch " << i << ": the gaze ray strayed from the ball";
    EXPECT_LT(worst, 15.0f) << "launch " << i;
    for (const std::string& v : navtest::attentionFirstViolations(recs)) ADD_FAILURE() << "launch " << i << ": " << v;
    // Standing still after the catch.
    EXPECT_LT(recs.back()["actors"]["fred"]["speed"].get<double>(), 0.05) << "launch " << i;
  }
  std::printf("scene: %d of %d launches caught (eyes within 0.5 m of the ball at eye height)\n", caught, n);
  EXPECT_GE(caught * 10, n * 8) << caught << " of " << n << " caught";
}

}  // namespace
}  // namespace gp
