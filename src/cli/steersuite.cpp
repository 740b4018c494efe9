// geppetto steersuite TESTCASE.xml [--scene OUT.json] [--steering attention|detour] [--seed S] [--dump OUT.jsonl]
// Reads a SteerSuite test case (docs/steersuite.md), expands its random regions as SteerSuite's
// reader does, converts it to a Geppetto scene and prints what it holds; --scene writes the scene.
// Running the steering (and so --dump and the metrics of a run) needs the walking agents of
// issue 6, which do not exist yet: asking for it says so and exits 1.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "comms/error.h"
#include "world/scene_file.h"
#include "world/steersuite/steersuite_scene.h"

namespace gp::cli {
namespace {

struct SteersuiteArgs {
  std::string testcase;
  std::string scene;
  std::string steering;
  std::string dump;
  CommonOptions common;
};

int steersuite(const SteersuiteArgs& a) {
  using namespace gp::steersuite;
  const TestCase tc = readTestCase(a.testcase);
  const ExpandedCase x = expandTestCase(tc);
  ConvertOptions opts;
  if (a.common.seed) opts.seed = *a.common.seed;
  const ConvertedCase c = convertToScene(x, opts);
  size_t regions = 0, fromRandom = 0, regionBoxes = 0;
  for (const AgentSpec& s : tc.agents) regions += s.kind == AgentSpec::Region;
  for (const ObstacleSpec& s : tc.obstacles) regions += s.kind == ObstacleSpec::Region;
  for (const Agent& ag : x.agents) fromRandom += ag.fromRandom;
  for (const Obstacle& o : x.obstacles) regionBoxes += o.fromRegion;
  std::cout << a.testcase << ": '" << tc.name << "' version " << tc.version << "\n"
            << "  agents: " << x.agents.size() << " (" << fromRandom << " placed at random)\n"
            << "  emitters: " << x.emitters.size() << "\n"
            << "  obstacles: " << x.obstacles.size() << " (" << regionBoxes << " from regions)\n"
            << "  random regions: " << regions << "\n"
            << "  cameras: " << tc.cameras.size() << "\n"
            << "  time limit: " << c.timeLimit << " s (" << c.scene.frames << " frames at " << c.scene.fps << " fps)\n";
  if (!a.scene.empty()) {
    saveScene(c.scene, a.scene);
    std::cout << "  scene written to " << a.scene << "\n";
  }
  if (!a.steering.empty() || !a.dump.empty()) {
    std::cerr << "geppetto steersuite: running the steering is not available yet: it needs the walking agents "
                 "(issue 6); only loading, expansion, conversion and --scene work now\n";
    return kBadInput;
  }
  return kOk;
}

GP_COMMAND("steersuite", "Load a SteerSuite test case, convert it to a scene (running it needs the walking agents)",
           [](CLI::App& sub) {
             auto a = std::make_shared<SteersuiteArgs>();
             sub.add_option("testcase", a->testcase, "SteerSuite test case (XML)")->required();
             sub.add_option("--scene", a->scene, "Write the converted scene (JSON) here");
             sub.add_option("--steering", a->steering, "Steering to run: attention or detour (not available yet)")
                 ->check(CLI::IsMember({"attention", "detour"}));
             sub.add_option("--dump", a->dump, "Per-frame dump of the run (JSONL; not available yet)");
             addCommonOptions(sub, a->common, kSeed);
             return [a] { return steersuite(*a); };
           });

}  // namespace
}  // namespace gp::cli
