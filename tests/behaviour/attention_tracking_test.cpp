// Tracking (4.4.4, 3.4.4): a car that drives behind a wall is dropped after two failed visibility
// tests; a ball that changes direction behind the wall is followed as a false object with its
// old velocity.
#include <gtest/gtest.h>

#include "attention_test_util.h"
#include "world/vision/occlusion_test.h"

namespace gp {
namespace {
using namespace attention_test;

vision::OrientedBox box(const PhysicalObject& o) {
  return vision::OrientedBox{*o.position.ptr(), glm::normalize(*o.orientation.ptr()), o.halfExtents()};
}

TEST(AttentionTracking, CarBehindAWallIsDroppedAfterTwoFailedTests) {
  Simulation sim(scene(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 150, "seed": 4,
    "objects": [
      {"id": "car", "shape": {"box": [4.2, 1.4, 1.8]}, "flags": ["moving"],
       "keys": [{"time": 0, "position": [-10, 0, 10]}, {"time": 6, "position": [20, 0, 10]}]},
      {"id": "wall", "shape": {"box": [10, 3, 0.3]}, "position": [6, 0, 5], "flags": ["occluding"]}],
    "actors": [{"id": "anna", "attention": {"move_eyes_probability": 1, "occlusion_retest_interval": 0.5,
      "gaze_length_mean": 20, "gaze_length_sd": 0, "glance_length_mean": 20, "glance_length_sd": 0},
      "requests": [{"time": 0.2, "kind": "immediate", "object": "car"}]}]})"));
  Actor& anna = *sim.findActor("anna");
  const PhysicalObject& car = *sim.world().find("car");
  const PhysicalObject& wallObject = *sim.world().find("wall");
  const int carIndex = static_cast<int>(car.index());
  int hidden = -1, broken = -1;
  for (int f = 5; f < 150 && broken < 0; ++f) {
    sim.timeline().goTo(f);
    const glm::vec3 eye = eyePosition(anna);
    const vision::OrientedBox wall = box(wallObject);
    const bool occ = vision::testOcclusion(eye, vision::occlusionTargetFromBox(box(car), eye), std::span(&wall, 1)).occluded;
    if (occ && hidden < 0) hidden = f;
    if (gazeValue<int>(anna, "focus_object") != carIndex) {
      broken = f;
      EXPECT_TRUE(occ) << "dropped while still visible, frame " << f;
    }
  }
  ASSERT_GT(hidden, 0);
  ASSERT_GT(broken, 0);
  // Tests every 0.5 s: the first failure comes within 0.5 s of the car disappearing, the second
  // 0.5 s later. One failed test must not be enough.
  const double gap = (broken - hidden) / 25.0;
  EXPECT_GE(gap, 0.5 - 0.02);
  EXPECT_LE(gap, 1.0 + 0.02);
}

TEST(AttentionTracking, BallThatTurnsBehindTheWallIsFollowedAsAFalseObject) {
  // The ball rolls along x at 4 m/s, goes behind the wall, and at 2.75 s turns to +z (hidden).
  Simulation sim(scene(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 150, "seed": 4,
    "objects": [
      {"id": "ball", "shape": {"sphere": 0.2}, "flags": ["moving"],
       "keys": [{"time": 0, "position": [-6, 1, 10]}, {"time": 2.75, "position": [5, 1, 10]}, {"time": 4.75, "position": [5, 1, 18]}]},
      {"id": "wall", "shape": {"box": [6, 3, 0.3]}, "position": [5, 0, 6], "flags": ["occluding"]}],
    "actors": [{"id": "anna", "attention": {"move_eyes_probability": 1, "occlusion_retest_interval": 1.0,
      "sharp_velocity_change": 1.0, "gaze_length_mean": 20, "gaze_length_sd": 0, "glance_length_mean": 20, "glance_length_sd": 0},
      "requests": [{"time": 0.2, "kind": "immediate", "object": "ball"}]}]})"));
  Actor& anna = *sim.findActor("anna");
  const PhysicalObject& ball = *sim.world().find("ball");
  const int ballIndex = static_cast<int>(ball.index());
  const int turn = secondsToFrame(2.75, 25);
  sim.timeline().goTo(turn - 1);
  ASSERT_EQ(gazeValue<int>(anna, "focus_object"), ballIndex);
  const glm::vec3 before = ball.centre();
  for (int k = 3; k <= 10; ++k) {
    sim.timeline().goTo(turn - 1 + k);
    ASSERT_EQ(gazeValue<int>(anna, "focus_object"), ballIndex) << k;
    const glm::vec3 expected = before + glm::vec3(4, 0, 0) * (k / 25.0f);  // the old velocity
    const glm::vec3 fix = gazeValue<glm::vec3>(anna, "fixation");
    EXPECT_LT(glm::length(fix - expected), 0.2f) << k;
    EXPECT_GT(glm::length(fix - ball.centre()), 0.4f) << k;  // not where the ball really is
  }
}

}  // namespace
}  // namespace gp
