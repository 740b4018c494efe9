// BackgroundCompute: stale frames computed on a worker give the same bits as computing them on
// the calling thread, whatever edits arrive in the middle; the hook sees the looked-at frame once it
// exists; hold() parks the worker.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "agents/scene/background_compute.h"

namespace gp {
namespace {

const char* kBackgroundScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 120, "seed": 11,
  "objects": [{"id": "crate", "shape": {"box": [0.5, 0.5, 0.5]}, "position": [1, 0, 3], "features": {"interest": 0.7}},
              {"id": "ball", "shape": {"sphere": 0.2}, "position": [-1, 0.5, 4], "features": {"interest": 0.3}}],
  "actors": [{"id": "anna", "position": [0, 0, 0]}, {"id": "bob", "position": [2, 0, 0], "yaw": -30}]})";

std::vector<std::vector<uint8_t>> allStates(Document& d) {
  std::vector<std::vector<uint8_t>> out;
  for (int f = 0; f < d.scene().frames; f += 7) {
    d.sim().timeline().goTo(f);
    out.push_back(d.sim().timeline().captureState());
  }
  return out;
}

void edits(Document& d, int k) {
  d.moveObject("crate", 10 + 9 * k, glm::vec3(1.0f + 0.3f * k, 0, 3));
  d.setComm("actors.anna.attention.look_forward", 5 * k, 0.1 * k);
}

bool waitUntil(const std::function<bool()>& f, double seconds = 20) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!f()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(BackgroundCompute, EditsDuringWorkerComputationGiveTheSameBitsAsComputingInline) {
  Document inline_(parseSceneText(kBackgroundScene, "s.json"));
  for (int k = 0; k < 4; ++k) edits(inline_, k);
  const auto expected = allStates(inline_);

  Document d(parseSceneText(kBackgroundScene, "s.json"));
  {
    BackgroundCompute bg(d, {});
    bg.lookAt(60);
    for (int k = 0; k < 4; ++k) {
      // Let the worker get some way, then edit in the middle of its work.
      waitUntil([&] { return bg.framesComputed() > 15 * (k + 1); });
      auto l = bg.lock();
      edits(d, k);
    }
    ASSERT_TRUE(waitUntil([&] { return bg.framesReady() == 120; })) << "the worker computes every stale frame";
    auto l = bg.lock();
    EXPECT_FALSE(bg.failed()) << bg.error();
  }
  EXPECT_EQ(allStates(d), expected);
}

TEST(BackgroundCompute, TheHookSeesTheLookedAtFrameOnceComputedAndRequestedFrames) {
  Document d(parseSceneText(kBackgroundScene, "s.json"));
  std::vector<std::pair<int, int>> seen;  // (frame asked, frame the timeline shows)
  BackgroundCompute bg(d, [&](int f) { seen.emplace_back(f, d.sim().timeline().frame()); });
  bg.lookAt(40);
  // The worker starts in the constructor looking at frame 0, so on a loaded machine it may show
  // (and hook) frame 0 before lookAt(40) arrives; what matters is that 40 is hooked, showing 40.
  auto hooked = [&](int f) {
    for (const auto& s : seen)
      if (s.first == f) return true;
    return false;
  };
  ASSERT_TRUE(waitUntil([&] {
    auto l = bg.lock();
    return hooked(40);
  }));
  {
    auto l = bg.lock();
    for (const auto& s : seen)
      if (s.first == 40) { EXPECT_EQ(s.second, 40) << "the hook runs with the timeline showing its frame"; }
  }
  ASSERT_TRUE(waitUntil([&] { return bg.framesReady() == 120; }));
  bg.request(7);
  ASSERT_TRUE(waitUntil([&] {
    auto l = bg.lock();
    return seen.back().first == 7;
  }));
  auto l = bg.lock();
  EXPECT_EQ(seen.back().second, 7);
}

TEST(BackgroundCompute, HoldParksTheWorkerBetweenFrames) {
  Document d(parseSceneText(kBackgroundScene, "s.json"));
  // Started held (a worker started free may compute many frames before a hold(true) arrives on a
  // loaded machine): nothing is computed until released.
  BackgroundCompute bg(d, {}, /*startHeld=*/true);
  bg.lookAt(100);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const long a = bg.framesComputed();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(bg.framesComputed(), a) << "held: no frame computed";
  EXPECT_EQ(a, 0);
  bg.hold(false);
  EXPECT_TRUE(waitUntil([&] { return bg.framesReady() == 120; }));
}

}  // namespace
}  // namespace gp
