// geppetto steersuite: converts a SteerSuite test case and writes the scene (--convert-only), runs
// it with either steering and prints SteerSuite's metrics; a bad file names the file and line.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

fs::path steersuiteDir() {
  const char* env = std::getenv("GEPPETTO_SHARED");
  const fs::path shared = env && *env ? fs::path(env) : fs::path(GEPPETTO_SOURCE_DIR) / ".." / "shared";
  return shared / "steersuite" / "testcases";
}

class SteersuiteCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string p = (fs::temp_directory_path() / "gp_steer_XXXXXX").string();
    dir_ = ::mkdtemp(p.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  int run(const std::string& args, std::string& out, std::string& err) {
    const fs::path o = dir_ / "stdout", e = dir_ / "stderr";
    const std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(GEPPETTO_BINARY) + "' " + args + " >'" + o.string() +
                            "' 2>'" + e.string() + "' </dev/null";
    const int raw = std::system(cmd.c_str());
    out = slurp(o);
    err = slurp(e);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128;
  }
  fs::path dir_;
};

TEST_F(SteersuiteCli, ConvertsAndWritesTheScene) {
  const std::string scene = (dir_ / "forest.json").string();
  std::string out, err;
  const int status =
      run("steersuite '" + (steersuiteDir() / "forest.xml").string() + "' --convert-only --scene '" + scene + "'", out, err);
  EXPECT_EQ(status, 0) << err;
  EXPECT_NE(out.find("agents: 500 (500 placed at random)"), std::string::npos) << out;
  EXPECT_NE(out.find("obstacles: 700 (696 from regions)"), std::string::npos) << out;
  ASSERT_TRUE(fs::exists(scene));
  // The written scene is a valid scene file.
  EXPECT_EQ(run("validate '" + scene + "'", out, err), 0) << err;
  EXPECT_NE(out.find("500 actors"), std::string::npos) << out;
}

TEST_F(SteersuiteCli, RunsBothSteeringModesAndPrintsTheMetrics) {
  const std::string file = (steersuiteDir() / "simple-2.xml").string();
  for (const char* mode : {"attention", "detour"}) {
    SCOPED_TRACE(mode);
    const std::string results = (dir_ / (std::string(mode) + ".json")).string();
    const std::string scene = (dir_ / (std::string(mode) + "_scene.json")).string();
    std::string out, err;
    const int status = run("steersuite '" + file + "' --steering " + mode + " --results '" + results + "' --scene '" + scene +
                               "' --dump '" + (dir_ / "dump.jsonl").string() + "'",
                           out, err);
    ASSERT_EQ(status, 0) << err;
    EXPECT_NE(out.find(std::string("steering: ") + mode), std::string::npos) << out;
    EXPECT_NE(out.find("agent0: goals 1/1 reached, collisions 0"), std::string::npos) << out;
    EXPECT_NE(out.find("reached: 1/1"), std::string::npos) << out;
    EXPECT_NE(out.find("composite01: "), std::string::npos) << out;
    EXPECT_NE(out.find("us per actor-frame"), std::string::npos) << out;
    const std::string json = slurp(results);
    EXPECT_NE(json.find("\"composite01\""), std::string::npos) << json;
    EXPECT_NE(json.find("\"reached\": 1"), std::string::npos) << json;
    // The scene as run: the desired speed is the walk's speed modifier; a valid scene.
    EXPECT_NE(slurp(scene).find("speed_modifier"), std::string::npos);
    EXPECT_EQ(run("validate '" + scene + "'", out, err), 0) << err;
    // One dump record per frame, frame 0 included.
    const std::string dump = slurp(dir_ / "dump.jsonl");
    EXPECT_GT(std::count(dump.begin(), dump.end(), '\n'), 100);
  }
  std::string out, err;
  EXPECT_EQ(run("steersuite '" + file + "' --steering other", out, err), 2);
}

TEST_F(SteersuiteCli, TheSceneAsRunSaysWhichAttentionAidsAreOn) {
  // The attention mode's planner and crowd steering are walking parameters of every actor of the
  // scene as run; --no-planner and --no-crowd leave them out.
  const std::string file = (steersuiteDir() / "simple-2.xml").string();
  const std::string scene = (dir_ / "aids.json").string();
  std::string out, err;
  ASSERT_EQ(run("steersuite '" + file + "' --max-seconds 1 --scene '" + scene + "'", out, err), 0) << err;
  EXPECT_NE(slurp(scene).find("\"crowd_steering\": true"), std::string::npos);
  EXPECT_NE(slurp(scene).find("\"planner\": true"), std::string::npos);
  ASSERT_EQ(run("steersuite '" + file + "' --max-seconds 1 --no-crowd --no-planner --scene '" + scene + "'", out, err), 0) << err;
  EXPECT_EQ(slurp(scene).find("crowd_steering"), std::string::npos);
  EXPECT_EQ(slurp(scene).find("\"planner\""), std::string::npos);
}

TEST_F(SteersuiteCli, ABadFileNamesTheFileAndLine) {
  const std::string bad = (dir_ / "bad.xml").string();
  std::ofstream(bad) << "<SteerBenchTestCase>\n<header>\n<version>9</version>\n</header>\n</SteerBenchTestCase>\n";
  std::string out, err;
  EXPECT_EQ(run("steersuite '" + bad + "'", out, err), 1);
  EXPECT_NE(err.find(bad + ":3: version '9'"), std::string::npos) << err;
}
}  // namespace
