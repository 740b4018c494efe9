// The occlusion test applied to the World's objects through the spatial grid.
#include <gtest/gtest.h>

#include "world/world_vision.h"

namespace gp {
namespace {

struct Scene : ::testing::Test {
  Timeline t{{.length = 2}};
  World w{t};
  PhysicalObject& add(const std::string& id, glm::vec3 size, glm::vec3 pos, float yawDeg, bool occluding) {
    PhysicalObject& o = w.addObject(id, makeBox(size), ObjectFlags{.occluding = occluding});
    o.position.setKey(0, pos);
    o.orientation.setKey(0, glm::angleAxis(glm::radians(yawDeg), glm::vec3(0, 1, 0)));
    return o;
  }
};

TEST_F(Scene, AWallBetweenHidesTheTargetAndNamesIt) {
  PhysicalObject& wall = add("wall", {6, 2.5f, 0.2f}, {0, 0, 4}, 0, true);
  PhysicalObject& can = add("can", {0.1f, 0.15f, 0.1f}, {0, 0, 8}, 0, false);
  PhysicalObject& side = add("side", {0.3f, 1, 0.3f}, {9, 0, 8}, 0, false);  // sight line passes x=4.5 at the wall
  w.addAgents();
  t.goTo(0);
  const glm::vec3 eye(0, 1.66f, 0);
  const Visibility v = testVisibility(w, eye, can);
  EXPECT_FALSE(v.visible);
  EXPECT_EQ(v.occluder, &wall);
  EXPECT_EQ(v.result.reason, vision::OcclusionReason::FullyOccluded);
  EXPECT_TRUE(testVisibility(w, eye, side).visible);  // the line of sight passes beside the wall
  EXPECT_TRUE(testVisibility(w, glm::vec3(0, 1.66f, 6), can).visible);  // from beyond the wall
}

TEST_F(Scene, OnlyOccludingObjectsHideAndTheViewerNeverHidesItself) {
  add("glass", {6, 2.5f, 0.2f}, {0, 0, 4}, 0, false);
  PhysicalObject& me = add("me", {1, 2, 1}, {0, 0, 0}, 0, true);
  PhysicalObject& can = add("can", {0.1f, 0.15f, 0.1f}, {0, 0, 8}, 0, false);
  w.addAgents();
  t.goTo(0);
  EXPECT_TRUE(testVisibility(w, glm::vec3(0, 1.66f, 0), can, &me).visible);
  EXPECT_FALSE(testVisibility(w, glm::vec3(0, 1.66f, 0), can, nullptr).visible);  // inside its own box
}

TEST_F(Scene, TheGridFindsTheSameOccludersAsPassingThemAll) {
  uint64_t s = 3;
  auto rnd = [&](float lo, float hi) {
    s = mix64(s);
    return lo + (hi - lo) * static_cast<float>(unitDouble(s));
  };
  std::vector<PhysicalObject*> occ, targets;
  for (int i = 0; i < 1500; ++i)
    occ.push_back(&add("o" + std::to_string(i), {rnd(0.2f, 4), rnd(0.3f, 3), rnd(0.2f, 4)},
                       {rnd(-100, 100), 0, rnd(-100, 100)}, rnd(0, 360), true));
  for (int i = 0; i < 200; ++i)
    targets.push_back(&add("t" + std::to_string(i), {0.5f, 1.0f, 0.5f}, {rnd(-100, 100), 0, rnd(-100, 100)}, 0, false));
  w.addAgents();
  t.goTo(0);
  std::vector<vision::OrientedBox> all;
  for (PhysicalObject* o : occ) all.push_back(orientedBoxOf(*o));
  int hidden = 0;
  for (PhysicalObject* target : targets) {
    const glm::vec3 eye = *target->position.ptr() + glm::vec3(rnd(-15, 15), 1.66f, rnd(-15, 15));
    const Visibility v = testVisibility(w, eye, *target);
    const auto ref = vision::testOcclusion(eye, vision::occlusionTargetFromBox(orientedBoxOf(*target), eye), all);
    ASSERT_EQ(v.visible, !ref.occluded) << target->id();
    hidden += !v.visible;
  }
  EXPECT_GT(hidden, 20);  // the scenes are dense enough for both answers to occur
  EXPECT_LT(hidden, 190);
}

}  // namespace
}  // namespace gp
