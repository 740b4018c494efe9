// geppetto steersuite: converts a SteerSuite test case and writes the scene; asking for a steering
// run says honestly that it is not available yet (exit 1); a bad file names the file and line.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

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
  const int status = run("steersuite '" + (steersuiteDir() / "forest.xml").string() + "' --scene '" + scene + "'", out, err);
  EXPECT_EQ(status, 0) << err;
  EXPECT_NE(out.find("agents: 500 (500 placed at random)"), std::string::npos) << out;
  EXPECT_NE(out.find("obstacles: 700 (696 from regions)"), std::string::npos) << out;
  ASSERT_TRUE(fs::exists(scene));
  // The written scene is a valid scene file.
  EXPECT_EQ(run("validate '" + scene + "'", out, err), 0) << err;
  EXPECT_NE(out.find("500 actors"), std::string::npos) << out;
}

TEST_F(SteersuiteCli, SteeringRunsAreNotAvailableYet) {
  std::string out, err;
  for (const char* mode : {"attention", "detour"}) {
    const int status = run("steersuite '" + (steersuiteDir() / "crossing-1.xml").string() + "' --steering " + mode, out, err);
    EXPECT_EQ(status, 1) << mode;
    EXPECT_NE(err.find("not available yet"), std::string::npos) << err;
    EXPECT_NE(err.find("issue 6"), std::string::npos) << err;
  }
  EXPECT_EQ(run("steersuite '" + (steersuiteDir() / "crossing-1.xml").string() + "' --steering other", out, err), 2);
}

TEST_F(SteersuiteCli, ABadFileNamesTheFileAndLine) {
  const std::string bad = (dir_ / "bad.xml").string();
  std::ofstream(bad) << "<SteerBenchTestCase>\n<header>\n<version>9</version>\n</header>\n</SteerBenchTestCase>\n";
  std::string out, err;
  EXPECT_EQ(run("steersuite '" + bad + "'", out, err), 1);
  EXPECT_NE(err.find(bad + ":3: version '9'"), std::string::npos) << err;
}
}  // namespace
