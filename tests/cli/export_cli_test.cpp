// `geppetto export`: the real command writes a BVH of an actor and a glTF of the scene, and exits
// 2 for bad usage and 1 for an actor the scene does not have. (The exported content itself is
// tested in tests/behaviour/mannequin_export_test.cpp.)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mannequin/bvh.h"

namespace {

namespace fs = std::filesystem;

#ifdef GEPPETTO_BINARY
int runGeppetto(const std::string& args, const fs::path& dir) {
  const std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(GEPPETTO_BINARY) + "' " + args + " >'" +
                          (dir / "stdout").string() + "' 2>'" + (dir / "stderr").string() + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128;
}
#endif

TEST(ExportCommand, WritesBvhAndGltfAndRefusesBadUse) {
#ifndef GEPPETTO_BINARY
  GTEST_SKIP() << "GEPPETTO_BINARY is not defined for this test executable";
#else
  const fs::path dir = fs::temp_directory_path() / ("geppetto_export_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scene = std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/drink_play.json";
  const fs::path bvh = dir / "anna.bvh", gltf = dir / "drink.gltf", glb = dir / "drink.glb";
  ASSERT_EQ(runGeppetto("export '" + scene + "' --bvh '" + bvh.string() + "' --actor anna --gltf '" + gltf.string() + "' --frames 0:9", dir), 0);
  const gp::BvhClip b = gp::loadBvh(bvh.string());
  EXPECT_EQ(b.frameCount(), 10);
  EXPECT_NEAR(b.frameTime, 1.0 / 30, 1e-9);
  EXPECT_GT(fs::file_size(gltf), 1000u);
  // The only actor is taken when --actor is left out; .glb gives binary glTF.
  ASSERT_EQ(runGeppetto("export '" + scene + "' --bvh '" + bvh.string() + "' --gltf '" + glb.string() + "' --frames 3", dir), 0);
  std::ifstream g(glb, std::ios::binary);
  char magic[4] = {};
  g.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "glTF");
  EXPECT_EQ(runGeppetto("export '" + scene + "'", dir), 2);  // nothing to write
  EXPECT_EQ(runGeppetto("export '" + scene + "' --bvh '" + bvh.string() + "' --actor nobody", dir), 1);
  fs::remove_all(dir);
#endif
}

}  // namespace
