// Searching (4.4.3): a target in the periphery pops out and is looked at; a target that cannot
// be seen produces the slow scans to the extreme left and right and then a search destination.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

std::string searchScene(bool hideTarget) {
  return std::string(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 300, "seed": 8,
    "objects": [
      {"id": "plain1", "shape": {"box": [0.4, 0.4, 0.4]}, "position": [-2, 0, 6]},
      {"id": "plain2", "shape": {"box": [0.4, 0.4, 0.4]}, "position": [2, 0, 7]},
      {"id": "mug", "shape": {"box": [0.3, 0.4, 0.3]}, "position": [0.5, 0, 9], "features": {"red": 1.0}})") +
         (hideTarget ? R"(, {"id": "wall", "shape": {"box": [4, 3, 0.3]}, "position": [0.5, 0, 6], "flags": ["occluding"]})" : "") +
         R"(],
    "actors": [{"id": "anna", "attention": {"move_eyes_probability": 1, "search_scan_speed": 60, "look_forward": 1, "maintain_gaze_angle": 0,
      "gaze_length_mean": 0.3, "gaze_length_sd": 0, "glance_length_mean": 0.3, "glance_length_sd": 0},
      "requests": [{"time": 0.4, "kind": "search", "feature": "red"}]}]})";
}

TEST(AttentionSearch, TargetInThePeripheryIsFound) {
  Simulation sim(scene(searchScene(false)));
  Actor& anna = *sim.findActor("anna");
  const int mug = static_cast<int>(sim.world().find("mug")->index());
  int found = -1;
  for (int f = 0; f < 60 && found < 0; ++f) {
    sim.timeline().goTo(f);
    if (countEvents(sim, EventType::SearchFound) > 0) found = f;
  }
  ASSERT_GE(found, 10);       // not before the request (0.4 s)
  EXPECT_LE(found, 10 + 9);   // as soon as the current 0.3 s look ends
  EXPECT_EQ(gazeValue<int>(anna, "focus_object"), mug);
  EXPECT_EQ(sim.frameRecord()["actors"]["anna"]["look_source"], "search");
}

TEST(AttentionSearch, HiddenTargetGivesLeftAndRightScansThenADestination) {
  Simulation sim(scene(searchScene(true)));
  Actor& anna = *sim.findActor("anna");
  int leftAt = -1, rightAt = -1, destAt = -1;
  double maxHead = 0, minHead = 0;
  for (int f = 0; f < 300 && destAt < 0; ++f) {
    sim.timeline().goTo(f);
    EXPECT_EQ(countEvents(sim, EventType::SearchFound), 0) << f;
    const double gaze = gazeYaw(anna), head = gazeValue<double>(anna, "head_yaw");
    maxHead = std::max(maxHead, head);
    minHead = std::min(minHead, head);
    if (leftAt < 0 && gaze > 88) leftAt = f;
    if (leftAt >= 0 && rightAt < 0 && gaze < -88) rightAt = f;
    if (countEvents(sim, EventType::SearchDestination) > 0) destAt = f;
  }
  ASSERT_GT(leftAt, 0);
  ASSERT_GT(rightAt, leftAt);
  ASSERT_GT(destAt, rightAt);
  EXPECT_GT(maxHead, 60);  // the head turns with the scan (the eyes cover the last 15 degrees)
  EXPECT_LT(minHead, -60);
  // The scans are slow: 90 degrees at 60 deg/s takes at least 1.5 s (less the head's start).
  EXPECT_GT(leftAt - 10, 25);
  EXPECT_GT(rightAt - leftAt, 2 * 25);
  // The destination lies in the semicircle ahead.
  const glm::vec3 d = anna.bundle().findChild("search")->get<glm::vec3>("destination").get();
  EXPECT_GT(d.z, 0.0f);
  EXPECT_EQ(*anna.bundle().findChild("search")->get<int>("destinations").ptr(), 1);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {
using namespace attention_test;

TEST(AttentionSearch, TheActorWalksToTheSearchDestination) {
  Simulation sim(scene(searchScene(true)));
  Actor& anna = *sim.findActor("anna");
  int destAt = -1;
  for (int f = 0; f < 300 && destAt < 0; ++f) {
    sim.timeline().goTo(f);
    if (countEvents(sim, EventType::SearchDestination) > 0) destAt = f;
  }
  ASSERT_GT(destAt, 0);
  const glm::vec3 d = anna.bundle().findChild("search")->get<glm::vec3>("destination").get();
  const glm::vec3 start = *anna.body().position.ptr();
  const float before = glm::distance(glm::vec2(start.x, start.z), glm::vec2(d.x, d.z));
  ASSERT_GT(before, 1.0f) << "a destination worth walking to";
  sim.timeline().goTo(std::min(destAt + 100, sim.timeline().length() - 1));
  const glm::vec3 p = *anna.body().position.ptr();
  EXPECT_LT(glm::distance(glm::vec2(p.x, p.z), glm::vec2(d.x, d.z)), before - 1.0f)
      << "4 s after the destination the actor has walked at least 1 m towards it";
  EXPECT_TRUE(*anna.bundle().child("walk").get<bool>("walking").ptr() || *anna.bundle().child("walk").get<bool>("arrived").ptr());
}

}  // namespace
}  // namespace gp
