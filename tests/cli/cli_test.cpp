// The command line's contract (issue 10): exit status 2 and one line on stderr for bad usage;
// exit status 1 and one line naming the file and the place in it (JSON path, or line and column)
// for a bad input file; --verbose adds detail under that line. Runs the real geppetto binary.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#ifndef GEPPETTO_BINARY
#error "GEPPETTO_BINARY (the path of the geppetto executable) must be defined by CMake"
#endif

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out, err;
  std::vector<std::string> errLines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string p = (fs::temp_directory_path() / "gp_cli_XXXXXX").string();
    dir_ = ::mkdtemp(p.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  // Runs geppetto with `args` (already quoted for the shell), no display, capturing both streams.
  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY '" + std::string(GEPPETTO_BINARY) + "' " + args + " >'" +
                            out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int raw = std::system(cmd.c_str());
    Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + (WIFSIGNALED(raw) ? WTERMSIG(raw) : 0);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  fs::path dir_;
};

const char* kGoodScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 10,
  "objects": [{"id": "bin", "shape": {"box": [0.5, 0.9, 0.5]}, "position": [2, 0, 6]}]})";

TEST_F(Cli, AGoodSceneValidatesWithStatusZero) {
  const Result r = run("validate '" + write("good.json", kGoodScene) + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ok: 1 objects"), std::string::npos) << r.out;
}

TEST_F(Cli, BadUsageExitsTwoWithOneLine) {
  for (const std::string args : {"--no-such-option", "no-such-subcommand", "simulate", "validate a.json b.json",
                                 "simulate scene.json --frames"}) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    ASSERT_EQ(r.errLines().size(), 1u) << args << ":\n" << r.err;
    EXPECT_EQ(r.err.rfind("geppetto: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("--help"), std::string::npos) << r.err;
  }
}

TEST_F(Cli, BadUsageWithVerboseAddsTheSubcommandsHelp) {
  const Result r = run("simulate --verbose");
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.errLines();
  ASSERT_GT(lines.size(), 3u) << r.err;
  EXPECT_EQ(lines[0].rfind("geppetto: ", 0), 0u);
  EXPECT_NE(r.err.find("--dump"), std::string::npos) << "the simulate subcommand's options:\n" << r.err;
}

TEST_F(Cli, ABadValueNamesTheFileAndTheJsonPath) {
  const std::string scene = write("bad value.json", R"({"format": "geppetto-scene/1", "frames": 10,
    "objects": [{"id": "ok", "shape": {"sphere": 1}},
                {"id": "bin", "shape": {"box": [0.5, -0.9, 0.5]}}]})");
  for (const std::string sub : {"validate", "simulate"}) {
    const Result r = run(sub + " '" + scene + "'");
    EXPECT_EQ(r.status, 1) << sub << "\n" << r.err;
    ASSERT_EQ(r.errLines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find(scene), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("objects[1].shape.box"), std::string::npos) << r.err;
  }
  // --verbose: the same first line, then the value found there and the command.
  const Result v = run("validate '" + scene + "' --verbose");
  EXPECT_EQ(v.status, 1);
  const auto lines = v.errLines();
  ASSERT_GE(lines.size(), 3u) << v.err;
  EXPECT_NE(lines[0].find("objects[1].shape.box"), std::string::npos);
  EXPECT_NE(v.err.find("objects[1].shape.box is: [0.5,-0.9,0.5]"), std::string::npos) << v.err;
  EXPECT_NE(v.err.find("command: geppetto validate"), std::string::npos) << v.err;
}

// A competence invocation's parameter, period and contact names are checked against the competence
// file by validate, as building the scene checks them: a misspelt slider name is the same one-line
// error from validate and simulate, naming the JSON path.
TEST_F(Cli, ValidateChecksACompetenceInvocationsNamesAgainstItsFile) {
  auto scene = [&](const std::string& name, const std::string& invocation) {
    return write(name, R"({"format": "geppetto-scene/1", "frames": 10,
      "objects": [{"id": "can1", "shape": {"box": [0.07, 0.12, 0.07]}, "position": [0.2, 0.9, 0.4]}],
      "actors": [{"id": "anna", "competences": [)" + invocation + "]}]}");
  };
  const std::string good = scene("good.json", R"({"file": "motions/competences/drink.json", "contacts": {"can": "can1"},
                                                  "params": {"drink": {"head_still": 1}}})");
  const Result ok = run("validate '" + good + "'");
  EXPECT_EQ(ok.status, 0) << ok.err;
  struct Case {
    const char* invocation;
    const char* path;
  };
  for (const Case c : {Case{R"({"file": "motions/competences/drink.json", "params": {"drink": {"head_stil": 1}}})",
                            "actors[0].competences[0].params.drink.head_stil: "},
                       Case{R"({"file": "motions/competences/drink.json", "params": {"drnk": {"head_still": 1}}})",
                            "actors[0].competences[0].params.drnk: "},
                       Case{R"({"file": "motions/competences/drink.json", "contacts": {"cup": "can1"}})",
                            "actors[0].competences[0].contacts.cup: "}}) {
    const std::string bad = scene("bad.json", c.invocation);
    for (const std::string sub : {"validate", "simulate"}) {
      const Result r = run(sub + " '" + bad + "'" + (sub == "simulate" ? " --dump -" : ""));
      EXPECT_EQ(r.status, 1) << sub << " " << c.path << "\n" << r.err;
      ASSERT_EQ(r.errLines().size(), 1u) << r.err;
      EXPECT_NE(r.err.find(bad + ": " + c.path), std::string::npos) << sub << "\n" << r.err;
    }
  }
}

// `--set` with a '*' segment sets a parameter of every actor at once: both walkers of a head-on
// scene go half as far in 60 frames at speed_modifier 0.5; a misspelt name after the '*' is bad
// input naming the first actor's full path.
TEST_F(Cli, SetWithAStarReachesEveryActor) {
  const std::string scene = write("two.json", R"({"format": "geppetto-scene/1", "frames": 60, "seed": 1,
    "actors": [{"id": "anna", "position": [0, 0, 0], "destinations": [[0, 0, 14]]},
               {"id": "bob", "position": [3, 0, 14], "yaw": 180, "destinations": [[3, 0, 0]]}]})");
  // How far each walker got along z by the last frame (the dump's last line).
  auto travelled = [&](const std::string& extra) {
    const Result r = run("simulate '" + scene + "' --dump -" + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    const size_t end = r.out.find_last_not_of('\n');
    const size_t start = end == std::string::npos ? std::string::npos : r.out.rfind('\n', end);
    if (end == std::string::npos) return std::vector<double>{};
    const auto last = nlohmann::json::parse(r.out.substr(start == std::string::npos ? 0 : start + 1, std::string::npos));
    return std::vector<double>{std::abs(last["actors"]["anna"]["root"][2].get<double>() - 0.0),
                               std::abs(last["actors"]["bob"]["root"][2].get<double>() - 14.0)};
  };
  const auto plain = travelled(""), slow = travelled(" --set 'actors.*.walking.speed_modifier=0.5'");
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(slow.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_GT(plain[i], 1.0) << i;
    EXPECT_LT(slow[i], 0.6 * plain[i]) << i;
  }
  const Result bad = run("simulate '" + scene + "' --dump - --set 'actors.*.walking.speed_modifer=0.5'");
  EXPECT_EQ(bad.status, 1);
  ASSERT_EQ(bad.errLines().size(), 1u) << bad.err;
  EXPECT_NE(bad.err.find("no comm 'actors.anna.walking.speed_modifer'"), std::string::npos) << bad.err;
}

TEST_F(Cli, AJsonSyntaxErrorNamesTheLineAndColumn) {
  const std::string scene = write("syntax.json", "{\"format\": \"geppetto-scene/1\",\n  \"frames\": 10,,\n}\n");
  const Result r = run("validate '" + scene + "'");
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(scene + ": line 2"), std::string::npos) << r.err;
  const Result v = run("validate '" + scene + "' --verbose");
  EXPECT_NE(v.err.find("line 2:   \"frames\": 10,,"), std::string::npos) << "the line quoted:\n" << v.err;
  EXPECT_NE(v.err.find("^"), std::string::npos) << v.err;
}

TEST_F(Cli, AMissingFileIsBadInputNamingIt) {
  const std::string missing = (dir_ / "nowhere.json").string();
  const Result r = run("simulate '" + missing + "' --dump -");
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "nothing is dumped for a scene that did not load";
}

TEST_F(Cli, ABadFramesRangeIsBadInputNotACrash) {
  const std::string scene = write("good.json", kGoodScene);
  const Result r = run("simulate '" + scene + "' --frames 5:50 --dump -");
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.errLines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
}

// What the viewer saved beside the scene (its sidecar of keyed edits) is part of the scene for every
// command: a simulate of a scene whose bin was dragged at frame 5 dumps the bin at its new place from
// frame 5 on, and where it was before.
TEST_F(Cli, SimulateIncludesTheViewersSavedEdits) {
  const std::string scene = write("street.json", kGoodScene);
  write("street.edits.json", R"({"format": "geppetto-edits/1",
    "edits": [{"path": "objects.bin.position", "frame": 0, "value": [2, 0, 6], "interp": "step"},
              {"path": "objects.bin.position", "frame": 5, "value": [4, 0, 6], "interp": "step"}]})");
  const Result r = run("simulate '" + scene + "' --dump -");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  int frame = 0;
  for (std::string l; std::getline(lines, l); ++frame) {
    const bool moved = l.find(R"("bin":{"orientation":[0.0,0.0,0.0,1.0],"position":[4.0,0.0,6.0]})") != std::string::npos;
    const bool home = l.find(R"("bin":{"orientation":[0.0,0.0,0.0,1.0],"position":[2.0,0.0,6.0]})") != std::string::npos;
    EXPECT_EQ(moved, frame >= 5) << "frame " << frame << ": " << l.substr(0, 300);
    EXPECT_EQ(home, frame < 5) << "frame " << frame << ": " << l.substr(0, 300);
  }
  EXPECT_EQ(frame, 10);
  // A broken sidecar is bad input naming it, not silently ignored.
  write("street.edits.json", R"({"format": "geppetto-edits/1", "edits": [{"path": "objects.nothing.position", "frame": 5, "value": [4, 0, 6]}]})");
  const Result bad = run("simulate '" + scene + "' --dump -");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("street.edits.json: edits[0]"), std::string::npos) << bad.err;
}

}  // namespace
