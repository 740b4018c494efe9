// Peripheral vision (4.4.6): an approaching moving object with a TTC under the immediate
// threshold captures attention once, when it enters the periphery (not re-rolled every frame);
// objects in view join the aware list and leave it when they pass behind.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

TEST(AttentionPeriphery, ApproachingCarIsCapturedOnceAndLeavesTheAwareListBehind) {
  Simulation sim(scene(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 125, "seed": 9,
    "objects": [
      {"id": "car", "shape": {"box": [1.8, 1.4, 4.2]}, "flags": ["moving"],
       "keys": [{"time": 0, "position": [1.5, 0, 20]}, {"time": 4, "position": [1.5, 0, -20]}]},
      {"id": "bench", "shape": {"box": [1.5, 0.5, 0.5]}, "position": [-2, 0, 6]}],
    "actors": [{"id": "anna", "attention": {"immediate_ttc": 3.0, "peripheral_monitor_probability": 1.0,
      "move_eyes_probability": 1, "look_forward": 1, "gaze_length_mean": 0.3, "gaze_length_sd": 0,
      "glance_length_mean": 0.3, "glance_length_sd": 0}}]})"));
  Actor& anna = *sim.findActor("anna");
  const int car = static_cast<int>(sim.world().find("car")->index());
  const int bench = static_cast<int>(sim.world().find("bench")->index());
  sim.timeline().goTo(0);
  EXPECT_EQ(gazeValue<int>(anna, "focus_object"), car);  // TTC 2 s < 3 s: immediate
  EXPECT_EQ(gazeValue<int>(anna, "look_source"), static_cast<int>(LookSource::Immediate));
  const auto& aware0 = gazeValue<std::vector<int32_t>>(anna, "aware");
  EXPECT_NE(std::find(aware0.begin(), aware0.end(), car), aware0.end());
  EXPECT_NE(std::find(aware0.begin(), aware0.end(), bench), aware0.end());
  int immediateLooks = 0;
  bool carAwareAtEnd = true;
  forEachLookStart(sim, anna, 0, 125, [&](int) {
    if (gazeValue<int>(anna, "look_source") == static_cast<int>(LookSource::Immediate)) ++immediateLooks;
  });
  sim.timeline().goTo(124);  // the car is 20 m behind
  const auto& aware = gazeValue<std::vector<int32_t>>(anna, "aware");
  carAwareAtEnd = std::find(aware.begin(), aware.end(), car) != aware.end();
  EXPECT_EQ(immediateLooks, 1);  // judged once, though it stays in view for 2 s
  EXPECT_FALSE(carAwareAtEnd);
  EXPECT_NE(std::find(aware.begin(), aware.end(), bench), aware.end());
}

}  // namespace
}  // namespace gp
