// Monitoring (4.4.3): look counts follow the intervals, the most overdue request goes first, and
// maximum looks and purge requests are honoured.
#include <gtest/gtest.h>

#include "agents/attention/monitor_list.h"
#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

std::string threeBoxes(const std::string& requests, int frames, const std::string& gaze = "0.3") {
  return R"({"format": "geppetto-scene/1", "fps": 25, "frames": )" + std::to_string(frames) + R"(, "seed": 11,
  "objects": [
    {"id": "a", "shape": {"box": [0.4, 0.4, 0.4]}, "position": [-3, 1, 8]},
    {"id": "b", "shape": {"box": [0.4, 0.4, 0.4]}, "position": [0, 1, 8]},
    {"id": "c", "shape": {"box": [0.4, 0.4, 0.4]}, "position": [3, 1, 8]}],
  "actors": [{"id": "anna", "attention": {"look_forward": 1.0, "move_eyes_probability": 1.0,
     "glance_length_mean": )" + gaze + R"(, "glance_length_sd": 0, "gaze_length_mean": )" + gaze + R"(, "gaze_length_sd": 0},
    "requests": [)" + requests + "]}]}";
}

// Monitor looks per object, in order of their start.
std::vector<std::string> monitorLooks(Simulation& sim, int frames) {
  Actor& anna = *sim.findActor("anna");
  std::vector<std::string> looks;
  forEachLookStart(sim, anna, 0, frames, [&](int) {
    if (gazeValue<int>(anna, "look_source") != static_cast<int>(LookSource::Monitor)) return;
    looks.push_back(sim.world().object(static_cast<uint32_t>(gazeValue<int>(anna, "focus_object"))).id());
  });
  return looks;
}

TEST(AttentionMonitor, LookCountsFollowTheIntervals) {
  const int frames = 60 * 25;
  Simulation sim(scene(threeBoxes(R"({"time": 0, "kind": "monitor", "object": "a", "interval": 2},
     {"time": 0, "kind": "monitor", "object": "b", "interval": 3},
     {"time": 0, "kind": "monitor", "object": "c", "interval": 5})", frames + 1)));
  std::map<std::string, int> n;
  for (const auto& id : monitorLooks(sim, frames + 1)) ++n[id];
  EXPECT_NEAR(n["a"], 30, 0.15 * 30) << n["a"];
  EXPECT_NEAR(n["b"], 20, 0.15 * 20) << n["b"];
  EXPECT_NEAR(n["c"], 12, 0.15 * 12) << n["c"];
}

TEST(AttentionMonitor, MostOverdueFirst) {
  // A first look of 2 s; both requests fall due during it; "b" (due at 0.5 s) is more overdue
  // than "a" (due at 1 s) although "a" came first.
  Simulation sim(scene(threeBoxes(R"({"time": 0, "kind": "monitor", "object": "a", "interval": 6, "next_look_time": 1.0},
     {"time": 0, "kind": "monitor", "object": "b", "interval": 6, "next_look_time": 0.5})", 200, "2.0")));
  const auto looks = monitorLooks(sim, 200);
  ASSERT_GE(looks.size(), 2u);
  EXPECT_EQ(looks[0], "b");
  EXPECT_EQ(looks[1], "a");
}

TEST(AttentionMonitor, MaximumLooksAndPurgeAreHonoured) {
  const int frames = 20 * 25;
  Simulation sim(scene(threeBoxes(R"({"time": 0, "kind": "monitor", "object": "a", "interval": 1, "max_looks": 3},
     {"time": 0, "kind": "monitor", "object": "b", "interval": 1},
     {"time": 5, "kind": "purge", "object": "b"})", frames)));
  Actor& anna = *sim.findActor("anna");
  int aLooks = 0, bBefore = 0, bAfter = 0;
  forEachLookStart(sim, anna, 0, frames, [&](int f) {
    if (gazeValue<int>(anna, "look_source") != static_cast<int>(LookSource::Monitor)) return;
    const std::string id = sim.world().object(static_cast<uint32_t>(gazeValue<int>(anna, "focus_object"))).id();
    if (id == "a") ++aLooks;
    if (id == "b") ++(f <= 125 ? bBefore : bAfter);
  });
  EXPECT_EQ(aLooks, 3);
  EXPECT_GE(bBefore, 3);
  EXPECT_EQ(bAfter, 0);
}

TEST(AttentionMonitor, ASecondRequestForTheSameTargetRenewsTheFirst) {
  // "a" every 2 s, then from 10 s every 5 s. Renewed, it gets about 4 looks in the last 20 s; kept
  // as a second copy beside the first, it would get those and the 2 s ones, about 14.
  const int frames = 30 * 25;
  Simulation sim(scene(threeBoxes(R"({"time": 0, "kind": "monitor", "object": "a", "interval": 2},
     {"time": 10, "kind": "monitor", "object": "a", "interval": 5})", frames)));
  Actor& anna = *sim.findActor("anna");
  int before = 0, after = 0;
  forEachLookStart(sim, anna, 0, frames, [&](int f) {
    if (gazeValue<int>(anna, "look_source") != static_cast<int>(LookSource::Monitor)) return;
    ++(f < 10 * 25 ? before : after);
  });
  EXPECT_NEAR(before, 5, 1);
  EXPECT_NEAR(after, 4, 1);
}

TEST(AttentionMonitor, TheListKeepsOneRequestPerRequesterAndTarget) {
  MonitorList m;
  AttentionRequest r;
  r.kind = AttentionRequest::Monitor;
  r.target = AttentionRequest::Object;
  r.requester = 7;
  r.object = 3;
  r.interval = 2;
  m.add(r, 0);
  r.interval = 4;
  m.add(r, 1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.entries()[0].request.interval, 4);
  r.requester = 8;  // another agent's request for the same object is its own
  m.add(r, 1);
  r.requester = 7;
  r.object = 4;  // and so is the first agent's for another object
  m.add(r, 1);
  EXPECT_EQ(m.size(), 3u);
}

}  // namespace
}  // namespace gp
