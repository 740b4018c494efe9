// Immediate requests (4.4.3): attended by the frame after they are sent, the busy notice while
// the immediate comm is locked, and the three rejections of 4.4.4 with their reason events.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

const char* kRoom = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 200, "seed": 3,
  "objects": [
    {"id": "cup", "shape": {"box": [0.3, 0.3, 0.3]}, "position": [-3, 1, 6]},
    {"id": "vase", "shape": {"box": [0.3, 0.5, 0.3]}, "position": [3, 0, 8]},
    {"id": "near", "shape": {"box": [0.4, 0.4, 0.4]}, "position": [0.3, 0, 1.5]},
    {"id": "side", "shape": {"box": [0.4, 1.6, 0.4]}, "position": [6, 0, 3]},
    {"id": "wall", "shape": {"box": [4, 3, 0.2]}, "position": [0, 0, -4], "flags": ["occluding"]},
    {"id": "hidden", "shape": {"box": [0.5, 1.0, 0.5]}, "position": [0, 0, -8]}],
  "actors": [{"id": "anna", "position": [0, 0, 0], "yaw": 0,
    "attention": {"move_eyes_probability": 1.0, "gaze_length_mean": 2.0, "gaze_length_sd": 0.0, "glance_length_mean": 2.0, "glance_length_sd": 0.0},
    "requests": [{"time": 6, "kind": "immediate", "object": "vase"}]}]})";

TEST(AttentionImmediate, AttendedByTheFrameAfterItIsSentAndSecondRequesterIsBusy) {
  Simulation sim(scene(kRoom));
  Actor& anna = *sim.findActor("anna");
  auto& first = sim.timeline().add<Requester>("first", anna);
  auto& second = sim.timeline().add<Requester>("second", anna);
  const int cup = static_cast<int>(sim.world().find("cup")->index());
  first.plan[10] = {objectRequest(AttentionRequest::Immediate, sim.world(), "cup")};
  second.plan[12] = {objectRequest(AttentionRequest::Immediate, sim.world(), "vase")};
  sim.timeline().goTo(10);
  EXPECT_NE(gazeValue<int>(anna, "focus_object"), cup);
  sim.timeline().goTo(11);
  EXPECT_EQ(gazeValue<int>(anna, "focus_object"), cup);
  EXPECT_EQ(gazeValue<int>(anna, "look_source"), static_cast<int>(LookSource::Immediate));
  EXPECT_TRUE(gazeValue<bool>(anna, "eyes_on_target"));
  EXPECT_TRUE(*anna.bundle().findChild("requests")->get<bool>("immediate_locked").ptr());
  const auto rec = sim.frameRecord();
  EXPECT_EQ(rec["actors"]["anna"]["focus"]["object"], "cup");
  EXPECT_EQ(rec["actors"]["anna"]["look_source"], "immediate");
  // The fixation is the centre of the cup's bounding box.
  const glm::vec3 fix = gazeValue<glm::vec3>(anna, "fixation");
  EXPECT_NEAR(fix.x, -3, 1e-4);
  EXPECT_NEAR(fix.y, 1.15, 1e-4);
  EXPECT_NEAR(fix.z, 6, 1e-4);
  // The second requester, while the first look is in progress, is told it is busy.
  sim.timeline().goTo(13);
  EXPECT_EQ(countEvents(sim, EventType::Busy, EventReason::Busy), 1);
  EXPECT_EQ(gazeValue<int>(anna, "focus_object"), cup);
  sim.timeline().goTo(14);
  ASSERT_EQ(first.notices[11].size(), 1u);
  EXPECT_EQ(first.notices[11][0].status, RequestStatus::Attended);
  ASSERT_EQ(second.notices[13].size(), 1u);
  EXPECT_EQ(second.notices[13][0].status, RequestStatus::Busy);
}

TEST(AttentionImmediate, SceneRequestIsAttendedInItsFrameAndInterruptsTheLook) {
  Simulation sim(scene(kRoom));
  Actor& anna = *sim.findActor("anna");
  const int vase = static_cast<int>(sim.world().find("vase")->index());
  sim.timeline().goTo(149);
  EXPECT_NE(gazeValue<int>(anna, "focus_object"), vase);
  sim.timeline().goTo(150);  // 6 s at 25 fps
  EXPECT_EQ(gazeValue<int>(anna, "focus_object"), vase);
  EXPECT_EQ(countEvents(sim, EventType::AttentionShift), 1);
}

TEST(AttentionImmediate, RejectionsCarryTheirReason) {
  Simulation sim(scene(kRoom));
  Actor& anna = *sim.findActor("anna");
  auto& req = sim.timeline().add<Requester>("req", anna);
  AttentionRequest occluded = objectRequest(AttentionRequest::Immediate, sim.world(), "hidden");
  occluded.hasMinDistance = true;
  occluded.minDistance = -100;  // behind is allowed: only the wall can refuse it
  AttentionRequest tooNear = objectRequest(AttentionRequest::Immediate, sim.world(), "near");
  tooNear.hasMinDistance = true;
  tooNear.minDistance = 2.0;
  AttentionRequest visible = objectRequest(AttentionRequest::Immediate, sim.world(), "cup");
  req.plan[5] = {occluded};
  req.plan[20] = {tooNear};
  req.plan[40] = {visible};
  sim.timeline().goTo(6);
  EXPECT_EQ(countEvents(sim, EventType::RequestRejected, EventReason::Occluded), 1);
  EXPECT_EQ(sim.frameRecord()["events"][0]["reason"], "occluded");
  sim.timeline().goTo(21);
  EXPECT_EQ(countEvents(sim, EventType::RequestRejected, EventReason::TooNear), 1);
  sim.timeline().goTo(41);
  EXPECT_EQ(countEvents(sim, EventType::RequestRejected), 0);
  EXPECT_EQ(gazeValue<int>(anna, "focus_object"), static_cast<int>(sim.world().find("cup")->index()));
  sim.timeline().goTo(42);
  EXPECT_EQ(req.notices[6].at(0).reason, EventReason::Occluded);
  EXPECT_EQ(req.notices[21].at(0).reason, EventReason::TooNear);
  EXPECT_EQ(req.notices[41].at(0).status, RequestStatus::Attended);

  // Keep head still: a target 60 degrees to the side needs a head turn and is refused; one
  // within the eyes' reach is not.
  sim.applySet("actors.anna.attention.keep_head_still=true");
  auto& req2 = sim.timeline().add<Requester>("req2", anna);
  req2.plan[60] = {objectRequest(AttentionRequest::Immediate, sim.world(), "side")};
  sim.timeline().goTo(61);
  EXPECT_EQ(countEvents(sim, EventType::RequestRejected, EventReason::HeadMustStayStill), 1);
  EXPECT_EQ(gazeValue<double>(anna, "head_yaw"), 0.0);
}

}  // namespace
}  // namespace gp
