// Navigation scene 6 (issue 6; thesis Figures 6.15-6.22): the street, with the three attention
// presets of those figures (assets/scenes/nav_street_{look_around,look_forward,glance}.json). A car
// drives across the side road at the end of the pavement on a collision course with Anna, hidden by
// the corner building until about 7 s before they would meet. What she notices depends on where she
// looks (peripheral_monitor_probability 0, as in the forest), so the outcome is a proportion over
// seeds: looking around she first looks at the car earlier and mostly speeds up to pass in front of
// it; looking at the ground ahead she mostly sees it late and stops for it. In every run, with every
// preset: no bump, and attention first (each walk_around / step_over / stop_for / speed_up_for
// preceded within 3 s by a fixation and a collision_predicted for the object, or imminent_in_path).
// CI size: 20 seeds for each of the two contrasted presets, 10 for the glancing one (about 5 s in
// Release); GEPPETTO_FULL=1: 50 seeds each. In the sanitizer build (about 8x slower) 3 seeds each,
// with every per-run check but not the proportions, which are the Release run's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "navigation_test_util.h"

namespace gp {
namespace {
using navtest::events;
using navtest::rootOf;

bool full() {
  const char* f = std::getenv("GEPPETTO_FULL");
  return f && std::string(f) == "1";
}

constexpr float kRoad = 30.0f;        // m: the car's lane (its centre line, z)
constexpr double kCarAtPath = 30.0;   // s: the car's centre crosses Anna's line (x = 0)
constexpr float kCarHalfWidth = 0.9f;  // m: the car is 1.8 m wide across its motion
constexpr float kBody = 0.2f;          // m: the body radius of the bump detector
// The test runs to 38 s: the car is past at 30.8 s; the latest across its lane measured, 35.1 s
// (stopped 3.3 m short after Bob had held her up).
constexpr int kFrames = 38 * 25;

struct Run {
  double firstLookAtCar = -1;  // s, -1 when she never looked at it
  bool spedUp = false, stopped = false;
  int bumps = 0;
  std::vector<std::string> attentionViolations;
  float zWhenCarAtPath = 0;   // m, her root when the car's centre is on her line
  double crossedLane = -1;    // s, her root past the car's far side (z > road + half-width + body)
  float zAtStop = 0;          // m, where she was when she stopped for it
  int stillFrames = 0;        // frames standing (speed < 0.05 m/s) while stopped for it
};

Run runStreet(const SceneDescription& scene, uint64_t seed) {
  Simulation sim(scene, SimulationOptions{.seed = seed, .sets = {}});
  const auto recs = navtest::run(sim, kFrames);
  Run r;
  r.bumps = navtest::bumps(recs);
  r.attentionViolations = navtest::attentionFirstViolations(recs);
  for (const auto& rec : recs) {
    const double t = rec["time"].get<double>();
    if (r.firstLookAtCar < 0 && navtest::focusObject(rec, "anna") == "car") r.firstLookAtCar = t;
    const glm::vec3 p = rootOf(rec, "anna");
    if (r.crossedLane < 0 && p.z > kRoad + kCarHalfWidth + kBody) r.crossedLane = t;
  }
  r.zWhenCarAtPath = rootOf(recs[static_cast<size_t>(kCarAtPath * 25)], "anna").z;
  for (const auto& e : events(recs, "speed_up_for", "anna"))
    if (e.event["object"] == "car") r.spedUp = true;
  const auto stop = events(recs, "stop_for", "anna");
  const auto resume = events(recs, "resume", "anna");
  for (const auto& e : stop) {
    if (e.event["object"] != "car") continue;
    r.stopped = true;
    r.zAtStop = rootOf(recs[static_cast<size_t>(e.frame)], "anna").z;
    const int end = resume.empty() ? kFrames : resume.back().frame;
    for (int f = e.frame; f < end; ++f)
      if (recs[static_cast<size_t>(f)]["actors"]["anna"]["speed"].get<double>() < 0.05) ++r.stillFrames;
    break;
  }
  return r;
}

struct Preset {
  std::vector<Run> runs;
  int spedUp = 0, stopped = 0;
  double medianFirstLook = 0;
};

Preset runPreset(const std::string& file, int seeds) {
  const SceneDescription scene = navtest::sceneFile(file);
  Preset p;
  std::vector<double> looks;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Run r = runStreet(scene, static_cast<uint64_t>(seed));
    const std::string where = file + " seed " + std::to_string(seed);
    EXPECT_EQ(r.bumps, 0) << where;
    for (const std::string& v : r.attentionViolations) ADD_FAILURE() << where << ": " << v;
    EXPECT_FALSE(r.spedUp && r.stopped) << where << ": both sped up and stopped for the car";
    if (r.spedUp) {
      // In front of it: across its lane before its centre reaches her line.
      ++p.spedUp;
      EXPECT_GT(r.zWhenCarAtPath, kRoad + kCarHalfWidth + kBody) << where << ": sped up but not across in time";
    }
    if (r.stopped) {
      // Stopped short of its lane, stood, and crossed only after it had gone by (its rear clears
      // her line at 30.8 s).
      ++p.stopped;
      EXPECT_LT(r.zAtStop, kRoad - kCarHalfWidth - kBody) << where;
      EXPECT_GT(r.stillFrames, 5) << where;
      EXPECT_GT(r.crossedLane, kCarAtPath + (2.1 + kBody) / 3.0) << where;
    }
    // Everyone gets across the road in the end (by 38 s).
    EXPECT_GT(r.crossedLane, 0) << where << ": never crossed the road";
    looks.push_back(r.firstLookAtCar < 0 ? 1e9 : r.firstLookAtCar);
    std::printf("%s seed %d: first look at the car %.2f s, %s, across its lane at %.2f s\n", file.c_str(), seed,
                r.firstLookAtCar, r.spedUp ? "sped up" : r.stopped ? "stopped" : "neither", r.crossedLane);
    p.runs.push_back(r);
  }
  std::sort(looks.begin(), looks.end());
  const size_t n = looks.size();
  p.medianFirstLook = n % 2 ? looks[n / 2] : 0.5 * (looks[n / 2 - 1] + looks[n / 2]);
  return p;
}

TEST(NavigationStreet, LookingAroundSeesTheCarEarlierAndPassesInFrontLookingForwardStops) {
  const int seeds = full() ? 50 : navtest::kSanitized ? 3 : 20;
  const Preset around = runPreset("nav_street_look_around.json", seeds);
  const Preset forward = runPreset("nav_street_look_forward.json", seeds);
  std::printf("look_around: sped up %d / %d, stopped %d, median first look %.2f s\n", around.spedUp, seeds,
              around.stopped, around.medianFirstLook);
  std::printf("look_forward: sped up %d / %d, stopped %d, median first look %.2f s\n", forward.spedUp, seeds,
              forward.stopped, forward.medianFirstLook);
  // Measured (b862a11): CI (seeds 1-20) look_around sped up 16 and stopped 3, look_forward stopped
  // 16 and sped up 4; median first looks 22.9 / 27.7 s; no bump, no attention-first violation.
  // GEPPETTO_FULL=1 (seeds 1-50): look_around sped up 38, stopped 10; look_forward stopped 41, sped
  // up 9; medians 23.1 / 27.7 s; glance sped up 44, stopped 4; no bump or violation in 150 runs.
  if (navtest::kSanitized && !full()) return;
  EXPECT_LE(around.medianFirstLook, forward.medianFirstLook - 1.0) << "looking around should see the car at least 1 s earlier";
  EXPECT_GE(around.spedUp, (seeds * 6 + 9) / 10) << "looking around should mostly speed up (>= 60 %)";
  EXPECT_GE(forward.stopped, (seeds * 6 + 9) / 10) << "looking forward should mostly stop (>= 60 %)";
  EXPECT_GT(around.spedUp, forward.spedUp);
  EXPECT_GT(forward.stopped, around.stopped);
}

// The glancing preset of Figures 6.15-6.16: no claim about the car beyond the rules of every scene.
TEST(NavigationStreet, GlancingWalksTheStreetWithoutABump) {
  // (Measured over 20 seeds: sped up in 19; in the other the car was never on a collision course
  // with her when she looked at it - she was later to the road - and she crossed behind it.)
  const int seeds = full() ? 50 : navtest::kSanitized ? 3 : 10;
  const Preset glance = runPreset("nav_street_glance.json", seeds);
  std::printf("glance: sped up %d / %d, stopped %d, median first look %.2f s\n", glance.spedUp, seeds, glance.stopped,
              glance.medianFirstLook);
}

}  // namespace
}  // namespace gp
