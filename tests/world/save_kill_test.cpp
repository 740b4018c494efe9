// Saving never loses work (issue 10): a process killed with SIGKILL at a random moment of
// saveScene leaves on disk either the previous scene or the new one, complete - never a torn,
// empty or missing file. The child process saves two large scenes alternately, over and over;
// the parent kills it after a random delay spread over about two saves, then loads the file.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "comms/error.h"
#include "world/scene_file.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;

// A scene of `n` objects; `variant` changes every object's position so the two differ throughout.
gp::SceneDescription largeScene(int n, int variant) {
  gp::SceneDescription s;
  s.description = variant ? "the new scene" : "the old scene";
  s.frames = 100 + variant;
  s.seed = 11 + static_cast<uint64_t>(variant);
  s.objects.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    gp::ObjectDesc o;
    o.id = "o" + std::to_string(i);
    o.shape.box = {0.5f + 0.001f * static_cast<float>(i % 100), 1.0f, 0.5f};
    o.position = {static_cast<float>(i % 300) + 0.25f * static_cast<float>(variant), 0.0f, static_cast<float>(i / 300)};
    o.yaw = (i * 7 + variant * 13) % 360 - 180;
    o.features["interest"] = (i % 10) / 10.0;
    s.objects.push_back(std::move(o));
  }
  return s;
}

double nowSeconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

using gp::test::TempDir;

TEST(SaveKill, KilledSavesLeaveTheOldOrTheNewSceneComplete) {
  const TempDir dir;
  const std::string file = (dir.path / "scene.json").string();
  const gp::SceneDescription oldScene = largeScene(300, 0), newScene = largeScene(300, 1);
  const nlohmann::json oldJson = gp::sceneToJson(oldScene), newJson = gp::sceneToJson(newScene);
  ASSERT_NE(oldJson, newJson);

  // The exact bytes of each complete save; how long one save takes here (sanitizer builds are
  // slower): the kill delays span two saves.
  auto slurp = [&] {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  gp::saveScene(newScene, file);
  const std::string newText = slurp();
  const double t0 = nowSeconds();
  gp::saveScene(oldScene, file);
  const double saveSeconds = nowSeconds() - t0;
  const std::string oldText = slurp();
  ASSERT_EQ(gp::sceneToJson(gp::loadScene(file)), oldJson);
  ASSERT_GT(oldText.size(), 100'000u) << "a large scene";

  std::mt19937 rng(20260613);  // fixed seed: the same sequence of delays every run
  std::uniform_real_distribution<double> delay(0.0, 2.0 * saveSeconds);
  const double budget = 3.0;  // s of killing at most; the test stays under 5 s with the set-up
  const double start = nowSeconds();
  int kills = 0, sawOld = 0, sawNew = 0;
  for (int round = 0; round < 40 && nowSeconds() - start < budget; ++round) {
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(ready[0]);
      const char go = 1;
      if (::write(ready[1], &go, 1) != 1) ::_exit(3);
      try {
        for (;;) {
          gp::saveScene(newScene, file);
          gp::saveScene(oldScene, file);
        }
      } catch (...) {
        ::_exit(4);
      }
    }
    ::close(ready[1]);
    char go = 0;
    ASSERT_EQ(::read(ready[0], &go, 1), 1);  // the child is about to start saving
    ::close(ready[0]);
    const double wait = delay(rng);
    const timespec ts{static_cast<time_t>(wait), static_cast<long>((wait - static_cast<double>(static_cast<time_t>(wait))) * 1e9)};
    ::nanosleep(&ts, nullptr);
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the saving child ended by itself (status " << status << "): a save failed";
    ++kills;

    // Byte equality with a complete save is the cheap check every round; the file is also loaded
    // (and compared as a scene) the first time each outcome is seen and at the end.
    const std::string onDisk = slurp();
    const bool isOld = onDisk == oldText, isNew = onDisk == newText;
    if (!isOld && !isNew)
      FAIL() << "after kill " << kills << " (" << wait * 1000 << " ms in) the file is neither the old nor the new scene ("
             << onDisk.size() << " bytes)";
    if ((isOld && sawOld == 0) || (isNew && sawNew == 0)) {
      EXPECT_EQ(gp::sceneToJson(gp::loadScene(file)), isOld ? oldJson : newJson);
    }
    (isOld ? sawOld : sawNew) += 1;
  }
  EXPECT_NO_THROW(gp::loadScene(file));
  // Leftover temporary files of killed saves are allowed (they are hidden, named .scene.json.tmp-*);
  // the scene file itself must never be one of them.
  EXPECT_GE(kills, 8) << "too few kills to mean anything";
  RecordProperty("kills", kills);
  RecordProperty("old", sawOld);
  RecordProperty("new", sawNew);
  std::printf("save kill: %d kills (one save %.1f ms): %d old, %d new\n", kills, saveSeconds * 1000, sawOld, sawNew);
}

}  // namespace
