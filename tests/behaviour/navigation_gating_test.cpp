// The attention-gating switch (walking.attention_gating): on, only the object the actor fixates is
// tested for a collision; off, every obstacle near it is tested every frame. Both avoid the pillar
// of scene 1; without gating the collision is predicted no later, and not led by a fixation.
#include <gtest/gtest.h>

#include "navigation_test_util.h"

namespace gp {
namespace {

struct Outcome {
  int firstPredicted = -1;
  int bumps = 0;
  bool arrived = false;
  size_t violations = 0;
  int predictions = 0;
};

Outcome runPillar(bool gating) {
  SimulationOptions o;
  o.sets = {std::string("actors.anna.walking.attention_gating=") + (gating ? "true" : "false")};
  Simulation sim(navtest::sceneFile("nav_tall_obstacle.json"), o);
  const auto recs = navtest::run(sim);
  Outcome r;
  const auto pred = navtest::events(recs, "collision_predicted", "anna");
  r.predictions = static_cast<int>(pred.size());
  if (!pred.empty()) r.firstPredicted = pred[0].frame;
  r.bumps = navtest::bumps(recs);
  r.arrived = recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>();
  r.violations = navtest::attentionFirstViolations(recs).size();
  return r;
}

TEST(NavigationGating, BothSettingsAvoidThePillarAndUngatedPredictsNoLater) {
  const Outcome on = runPillar(true), off = runPillar(false);
  EXPECT_EQ(on.bumps, 0);
  EXPECT_EQ(off.bumps, 0);
  EXPECT_TRUE(on.arrived);
  EXPECT_TRUE(off.arrived);
  ASSERT_GE(on.firstPredicted, 0);
  ASSERT_GE(off.firstPredicted, 0);
  EXPECT_LE(off.firstPredicted, on.firstPredicted);
  EXPECT_EQ(on.violations, 0u);
  std::printf("first collision_predicted: gated frame %d, ungated frame %d; predictions %d / %d\n", on.firstPredicted,
              off.firstPredicted, on.predictions, off.predictions);
}

}  // namespace
}  // namespace gp
