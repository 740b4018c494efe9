// Issue 11's slide (SteerSuite's dense crowds): bodies slid metres backwards in a few frames, their
// planted foot off the floor, a few frames after walking round a neighbour close by on the way to
// a goal far off. The walk round put a point a metre ahead before the goal 150-180 m on; the
// path's spline gives that short segment a tangent from the long one beside it and loops 10 m
// behind the walker, and the step planner's Newton search, thrown by the loop, planned footfalls
// metres away, which the walk warped the body towards (the search now falls back to the first
// point one step on). Here the trigger in two actors: Anna sets off
// for a goal 150 m ahead with Bob standing 2 m in front of her, both 0.5 m in radius (as in the
// SteerSuite cases, so he is close enough to walk round at once).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "navigation_test_util.h"

namespace gp {
namespace {

TEST(NavigationDense, WalkingRoundANeighbourCloseAheadOfAFarGoalNeverSlides) {
  SceneDescription s;
  s.fps = 20;
  s.frames = 80;
  s.seed = 1;
  ActorDesc anna;
  anna.id = "anna";
  anna.position = {0, 0, 0};
  anna.yaw = 0;
  anna.destinations = {{0, 0, 150}};
  anna.walking["body_radius"] = 0.5;
  ActorDesc bob;
  bob.id = "bob";
  bob.position = {0.1f, 0, 2.0f};
  bob.yaw = 180;
  bob.walking["body_radius"] = 0.5;
  s.actors = {anna, bob};
  s.sourcePath = GEPPETTO_SOURCE_DIR;  // motions/walk.bvh
  Simulation sim(s);
  const auto recs = navtest::run(sim);
  ASSERT_FALSE(navtest::events(recs, "walk_around", "anna").empty()) << "the scene no longer makes her walk round Bob";
  // Per 0.05 s frame the pelvis moves about 5 cm at the walk's 1 m/s; with the defect it moved up
  // to 1.65 m (frames 54-61), 7.9 m back from the start, the planted foot's sole 0.64 m up.
  float step = 0.0f, planted = 0.0f, back = 0.0f;
  for (size_t i = 0; i < recs.size(); ++i) {
    const glm::vec3 r = navtest::rootOf(recs[i], "anna");
    if (i > 0) {
      const glm::vec3 q = navtest::rootOf(recs[i - 1], "anna");
      step = std::max(step, std::hypot(r.x - q.x, r.z - q.z));
    }
    back = std::max(back, -r.z);
    const auto& a = recs[i]["actors"]["anna"];
    const std::string foot = a["walk"]["planted"].get<std::string>() + "_foot";
    planted = std::max(planted, a["effectors"][foot][1].get<float>());
  }
  std::printf("largest step %.3f m per frame, planted sole at most %.3f m up, %.2f m behind the start\n", step, planted,
              back);
  EXPECT_LT(step, 0.15f);
  EXPECT_LT(planted, 0.05f);
  EXPECT_LT(back, 1.0f);  // the loop is still walked, 0.57 m back (docs/walking.md, Known shortcomings)
}

}  // namespace
}  // namespace gp
