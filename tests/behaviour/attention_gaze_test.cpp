// Eyes, head and shoulders (4.4.4): within the head threshold only the eyes move; beyond it the
// head turns at the head rotation speed; beyond the shoulder threshold the shoulders turn half
// as far as the head.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

// A small box at `yawDeg` (from +z towards +x, the actor's left), 10 m away, its centre at eye
// height; the actor looks straight ahead until the immediate request for it at frame 5.
struct Turn {
  std::vector<double> head, shoulders;
  std::vector<bool> eyes;
};
Turn turnTo(double yawDeg) {
  const double r = glm::radians(yawDeg);
  const std::string json = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 60, "seed": 2,
    "objects": [{"id": "t", "shape": {"box": [0.2, 0.2, 0.2]}, "position": [)" +
                           std::to_string(10 * std::sin(r)) + ", " + std::to_string(kEyeHeight - 0.1) + ", " +
                           std::to_string(10 * std::cos(r)) + R"(]}],
    "actors": [{"id": "anna", "attention": {"look_forward": 1, "maintain_gaze_angle": 0, "default_direction": [0, 0, 1],
      "move_eyes_probability": 1, "head_rotation_speed": 100, "head_threshold_yaw": 15, "head_threshold_pitch": 10,
      "shoulder_threshold_yaw": 30, "gaze_length_mean": 10, "gaze_length_sd": 0, "glance_length_mean": 10,
      "glance_length_sd": 0}}]})";
  Simulation sim(scene(json));
  Actor& anna = *sim.findActor("anna");
  auto& req = sim.timeline().add<Requester>("req", anna);
  req.plan[5] = {objectRequest(AttentionRequest::Immediate, sim.world(), "t")};
  Turn t;
  for (int f = 0; f < 60; ++f) {
    sim.timeline().goTo(f);
    t.head.push_back(gazeValue<double>(anna, "head_yaw"));
    t.shoulders.push_back(gazeValue<double>(anna, "shoulder_yaw"));
    t.eyes.push_back(gazeValue<bool>(anna, "eyes_on_target"));
  }
  return t;
}

TEST(AttentionGaze, WithinTheHeadThresholdOnlyTheEyesMove) {
  const Turn t = turnTo(10);
  for (int f = 0; f < 60; ++f) {
    EXPECT_EQ(t.head[f], 0.0) << f;
    EXPECT_EQ(t.shoulders[f], 0.0) << f;
  }
  EXPECT_TRUE(t.eyes[6]);
}

TEST(AttentionGaze, BeyondTheHeadThresholdTheHeadTurnsAtTheSetSpeed) {
  const Turn t = turnTo(25);  // beyond the head threshold, within the shoulders'
  // Attended at frame 6; 100 deg/s at 25 fps is 4 degrees a frame until it faces the target.
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(t.head[6 + k], std::min(4.0 * (k + 1), 25.0), 0.1) << k;
  EXPECT_NEAR(t.head[59], 25, 0.1);
  for (int f = 0; f < 60; ++f) EXPECT_EQ(t.shoulders[f], 0.0) << f;
}

TEST(AttentionGaze, BeyondTheShoulderThresholdTheShouldersTurnHalfAsFar) {
  const Turn t = turnTo(60);
  EXPECT_NEAR(t.head[59], 60, 0.1);
  EXPECT_NEAR(t.shoulders[59], 30, 0.1);
  for (int f = 0; f < 60; ++f)
    if (std::abs(t.head[f]) <= 30) { EXPECT_EQ(t.shoulders[f], 0.0) << f; }
  // To the right (negative yaw) the same, mirrored.
  const Turn r = turnTo(-60);
  EXPECT_NEAR(r.head[59], -60, 0.1);
  EXPECT_NEAR(r.shoulders[59], -30, 0.1);
}

}  // namespace
}  // namespace gp
