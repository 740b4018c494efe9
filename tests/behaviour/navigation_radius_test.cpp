// The actor's own body radius (walking.body_radius, default 0.2 m): the navigation agent keeps
// that much room - a wider actor walks round the pillar of scene 1 farther out, a narrower one
// closer in, and neither bumps. (For the SteerSuite cases, whose agents each have a radius.)
#include <gtest/gtest.h>

#include "navigation_test_util.h"

namespace gp {
namespace {

// Where she passes the pillar's middle (z = 6): her pelvis's x (the pillar spans x -0.25..0.55).
float xPassingThePillar(double radius, int* bumps, bool* arrived) {
  SceneDescription s = navtest::sceneFile("nav_tall_obstacle.json");
  s.actors[0].walking["body_radius"] = radius;
  Simulation sim(s);
  const auto recs = navtest::run(sim);
  *bumps = navtest::bumps(recs);
  *arrived = recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>();
  for (const auto& r : recs)
    if (navtest::rootOf(r, "anna").z >= 6.0f) return navtest::rootOf(r, "anna").x;
  return 0.0f;
}

TEST(NavigationRadius, AWiderBodyKeepsMoreRoom) {
  int bumpsDefault = 0, bumpsWide = 0, bumpsNarrow = 0;
  bool arrivedDefault = false, arrivedWide = false, arrivedNarrow = false;
  const float xDefault = xPassingThePillar(0.2, &bumpsDefault, &arrivedDefault);
  const float xWide = xPassingThePillar(0.5, &bumpsWide, &arrivedWide);
  const float xNarrow = xPassingThePillar(0.1, &bumpsNarrow, &arrivedNarrow);
  std::printf("passing the pillar at x = %.2f (radius 0.1), %.2f (0.2), %.2f (0.5)\n", xNarrow, xDefault, xWide);
  // All on its right (-x), each clear of its edge by at least its own radius.
  EXPECT_LT(xNarrow, -0.25f - 0.1f);
  EXPECT_LT(xDefault, -0.25f - 0.2f);
  EXPECT_LT(xWide, -0.25f - 0.5f);
  // The detour grows with the radius (measured: 0.19 m farther out for 0.3 m more radius, 0.11 m
  // closer in for 0.1 m less; a radius left unread would give the same path to within 1 cm).
  EXPECT_LT(xWide, xDefault - 0.1f);
  EXPECT_GT(xNarrow, xDefault + 0.05f);
  EXPECT_EQ(bumpsDefault + bumpsWide + bumpsNarrow, 0);
  EXPECT_TRUE(arrivedDefault && arrivedWide && arrivedNarrow);
}

}  // namespace
}  // namespace gp
