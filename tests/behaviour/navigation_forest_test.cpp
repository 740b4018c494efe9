// Navigation scene 7 (issue 6; thesis Figures 6.23-6.25): four actors walking through the forest
// (assets/scenes/nav_forest.json) at look_forward 0.9, 0.5 and 0.1 over a set of seeds. What they
// walk into depends on where they look: bumps into trees must not decrease as look_forward falls,
// 0.1 must bump significantly more than 0.9 (one-sided Mann-Whitney U over the per-run counts),
// and at 0.9 there is less than one bump per actor in ten runs. CI size: 12 seeds per preset
// (p < 0.05); GEPPETTO_FULL=1: the 50 seeds (p < 0.01). In the sanitizer build (about 12x
// slower) it runs 2 seeds per preset with the per-run checks only: the statistics are the Release
// run's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "navigation_test_util.h"

namespace gp {
namespace {

bool full() {
  const char* f = std::getenv("GEPPETTO_FULL");
  return f && std::string(f) == "1";
}

struct PresetRuns {
  std::vector<double> bumps;  // tree bumps per run (all actors)
  int arrivals = 0;           // actors arrived, over all runs
  int attentionViolations = 0;
};

PresetRuns runPreset(const SceneDescription& scene, double lookForward, int seeds) {
  SceneDescription s = scene;
  for (ActorDesc& a : s.actors) a.attention["look_forward"] = lookForward;
  PresetRuns out;
  for (int seed = 1; seed <= seeds; ++seed) {
    Simulation sim(s, SimulationOptions{.seed = static_cast<uint64_t>(seed), .sets = {}});
    const auto recs = navtest::run(sim);
    int trees = 0;
    for (const auto& e : navtest::events(recs, "bump"))
      if (e.event.value("object", "").rfind("tree", 0) == 0) ++trees;
    out.bumps.push_back(trees);
    for (const ActorDesc& a : s.actors)
      if (!navtest::events(recs, "arrived", a.id).empty()) ++out.arrivals;
    for (const std::string& v : navtest::attentionFirstViolations(recs)) {
      ++out.attentionViolations;
      ADD_FAILURE() << "look_forward " << lookForward << " seed " << seed << ": " << v;
    }
  }
  return out;
}

// One-sided Mann-Whitney U test that `high` tends to be larger than `low`: the normal
// approximation with the tie correction and a continuity correction. Returns the p value.
double mannWhitneyGreater(const std::vector<double>& high, const std::vector<double>& low) {
  struct V {
    double x;
    int group;
  };
  std::vector<V> all;
  for (double x : high) all.push_back({x, 0});
  for (double x : low) all.push_back({x, 1});
  std::sort(all.begin(), all.end(), [](const V& a, const V& b) { return a.x < b.x; });
  const double n1 = static_cast<double>(high.size()), n2 = static_cast<double>(low.size()), n = n1 + n2;
  double rankHigh = 0, ties = 0;
  for (size_t i = 0; i < all.size();) {
    size_t j = i;
    while (j < all.size() && all[j].x == all[i].x) ++j;
    const double t = static_cast<double>(j - i), rank = 0.5 * static_cast<double>(i + 1 + j);
    for (size_t k = i; k < j; ++k)
      if (all[k].group == 0) rankHigh += rank;
    ties += t * t * t - t;
    i = j;
  }
  const double u = rankHigh - n1 * (n1 + 1) / 2;
  const double sigma = std::sqrt(n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1))));
  if (sigma <= 0) return 1.0;
  const double z = (u - n1 * n2 / 2 - 0.5) / sigma;
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

TEST(NavigationForest, LookingAroundWalksIntoMoreTreesThanLookingForward) {
  const SceneDescription scene = navtest::sceneFile("nav_forest.json");
  ASSERT_EQ(scene.actors.size(), 4u);
  const int seeds = full() ? 50 : navtest::kSanitized ? 2 : 12;
  const PresetRuns forward = runPreset(scene, 0.9, seeds);
  const PresetRuns middle = runPreset(scene, 0.5, seeds);
  const PresetRuns around = runPreset(scene, 0.1, seeds);
  const double actorRuns = static_cast<double>(seeds * scene.actors.size());
  const double p = mannWhitneyGreater(around.bumps, forward.bumps);
  std::printf("forest, %d seeds: tree bumps 0.9 %.0f, 0.5 %.0f, 0.1 %.0f; per actor-run %.3f / %.3f / %.3f; "
              "one-sided Mann-Whitney p (0.1 > 0.9) %.2g; arrived %d / %d / %d of %.0f\n",
              seeds, mean(forward.bumps) * seeds, mean(middle.bumps) * seeds, mean(around.bumps) * seeds,
              mean(forward.bumps) / 4, mean(middle.bumps) / 4, mean(around.bumps) / 4, p, forward.arrivals,
              middle.arrivals, around.arrivals, actorRuns);
  EXPECT_EQ(forward.attentionViolations + middle.attentionViolations + around.attentionViolations, 0);
  if (navtest::kSanitized && !full()) return;
  // Not decreasing as look_forward falls.
  EXPECT_LE(mean(forward.bumps), mean(middle.bumps));
  EXPECT_LE(mean(middle.bumps), mean(around.bumps));
  // Significant between 0.9 and 0.1.
  EXPECT_LT(p, full() ? 0.01 : 0.05);
  // Fewer than one bump per actor in ten runs when looking forward.
  EXPECT_LT(mean(forward.bumps) * seeds / actorRuns, 0.1);
  // They get through the forest (the detours do not trap them).
  EXPECT_GE(forward.arrivals, 0.9 * actorRuns);
  EXPECT_GE(around.arrivals, 0.9 * actorRuns);
}

}  // namespace
}  // namespace gp
