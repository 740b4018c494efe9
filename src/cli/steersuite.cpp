// geppetto steersuite TESTCASE.xml [--steering attention|detour] [--seed S] [--dump OUT.jsonl]
//                    [--scene OUT.json] [--results OUT.json] [--max-seconds T] [--no-planner] [--no-crowd] [--convert-only]
// Reads a SteerSuite test case (docs/steersuite.md), expands its random regions as SteerSuite's
// reader does, converts it to a Geppetto scene and runs it with the chosen steering until every
// agent has reached its goals or the time limit; prints SteerSuite's per-agent metrics, the
// composite01 score and how many agents reached their goals.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "agents/steering/steersuite_run.h"
#include "cli/commands.h"
#include "comms/error.h"
#include "world/scene_file.h"
#include "world/steersuite/steersuite_scene.h"

namespace gp::cli {
namespace {

struct SteersuiteArgs {
  std::string testcase;
  std::string scene;
  std::string steering = "attention";
  std::string dump;
  std::string results;
  double maxSeconds = 0;
  bool convertOnly = false;
  bool noPlanner = false;
  bool noCrowd = false;
  CommonOptions common;
};

nlohmann::json resultJson(const steersuite::RunResult& r, const std::string& file, const std::string& steering) {
  nlohmann::json j;
  j["file"] = file;
  j["steering"] = steering;
  j["agents"] = r.agents.size();
  j["obstacles"] = r.converted.scene.objects.size();
  j["reached"] = r.reached;
  j["frames"] = r.frames;
  j["simulated_seconds"] = r.simulatedSeconds;
  j["time_limit"] = r.timeLimit;
  j["stopped_early"] = r.stoppedEarly;
  j["wall_seconds"] = r.wallSeconds;
  j["us_per_actor_frame"] = r.microsPerActorFrame;
  j["mean_collisions"] = r.metrics.meanCollisions;
  j["mean_time"] = r.metrics.meanTime;
  j["mean_energy"] = r.metrics.meanEnergy;
  j["composite01"] = r.metrics.composite01;
  int total = 0, colliding = 0;
  double finish = 0;
  nlohmann::json per = nlohmann::json::array();
  for (const steersuite::AgentResult& a : r.agents) {
    total += a.metrics.collisions;
    colliding += a.metrics.collisions > 0;
    finish += a.finishTime;
    per.push_back({{"id", a.id}, {"goals", a.goals}, {"goals_reached", a.goalsReached}, {"reached", a.reached},
                   {"finish_time", a.finishTime}, {"collisions", a.metrics.collisions}, {"time", a.metrics.time},
                   {"energy", a.metrics.energy}, {"score", a.metrics.score()}});
  }
  j["collisions"] = total;
  j["agents_colliding"] = colliding;
  j["mean_finish_time"] = r.reached ? finish / r.reached : 0.0;
  j["per_agent"] = per;
  return j;
}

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
  for (const steersuite::Agent& ag : x.agents) fromRandom += ag.fromRandom;
  for (const Obstacle& o : x.obstacles) regionBoxes += o.fromRegion;
  std::cout << a.testcase << ": '" << tc.name << "' version " << tc.version << "\n"
            << "  agents: " << x.agents.size() << " (" << fromRandom << " placed at random)\n"
            << "  emitters: " << x.emitters.size() << "\n"
            << "  obstacles: " << x.obstacles.size() << " (" << regionBoxes << " from regions)\n"
            << "  random regions: " << regions << "\n"
            << "  cameras: " << tc.cameras.size() << "\n"
            << "  time limit: " << c.timeLimit << " s (" << c.scene.frames << " frames at " << c.scene.fps << " fps)\n";
  if (a.convertOnly) {
    if (!a.scene.empty()) {
      saveScene(c.scene, a.scene);
      std::cout << "  scene written to " << a.scene << "\n";
    }
    return kOk;
  }

  RunOptions ro;
  ro.steering = a.steering == "detour" ? Steering::Detour : Steering::Attention;
  ro.seed = a.common.seed;
  ro.maxSeconds = a.maxSeconds;
  ro.planner = !a.noPlanner;
  ro.crowd = !a.noCrowd;
  std::ofstream dump;
  if (!a.dump.empty()) {
    dump.open(a.dump, std::ios::binary | std::ios::trunc);
    if (!dump) throw Error(a.dump + ": cannot open the dump file for writing");
    ro.dump = &dump;
  }
  const RunResult r = runTestCase(x, ro);
  if (!a.dump.empty() && !(dump.flush())) throw Error(a.dump + ": writing the dump failed");
  if (!a.scene.empty()) {
    // The scene as run: with the steering mode's walking and attention parameters.
    saveScene(r.converted.scene, a.scene);
    std::cout << "  scene written to " << a.scene << "\n";
  }
  for (const std::string& note : r.notes) std::cout << "  note: " << note << "\n";
  std::cout << "steering: " << a.steering << "\n" << std::fixed;
  for (const AgentResult& ag : r.agents)
    std::cout << "  " << ag.id << ": goals " << ag.goalsReached << "/" << ag.goals << (ag.reached ? " reached" : " not reached")
              << std::setprecision(2) << ", collisions " << ag.metrics.collisions << ", time " << ag.metrics.time << " s, energy "
              << ag.metrics.energy << ", score " << ag.metrics.score() << "\n";
  int total = 0;
  for (const AgentResult& ag : r.agents) total += ag.metrics.collisions;
  std::cout << std::setprecision(2) << "ran " << r.simulatedSeconds << " s (" << r.frames << " frames at 20 Hz" << ", limit "
            << r.timeLimit << " s" << (r.stoppedEarly ? ", cut by --max-seconds" : "") << ")\n"
            << "reached: " << r.reached << "/" << r.agents.size() << "\n"
            << "collisions: " << total << "\n"
            << std::setprecision(4) << "averages (collisions, time, energy): " << r.metrics.meanCollisions << " "
            << r.metrics.meanTime << " " << r.metrics.meanEnergy << "\n"
            << "composite01: " << r.metrics.composite01 << "\n"
            << std::setprecision(1) << "cost: " << r.microsPerActorFrame << " us per actor-frame (" << r.wallSeconds << " s)\n";
  if (!a.results.empty()) {
    std::ofstream out(a.results, std::ios::binary | std::ios::trunc);
    out << resultJson(r, a.testcase, a.steering).dump(1) << '\n';
    if (!out) throw Error(a.results + ": writing the results failed");
  }
  return kOk;
}

GP_COMMAND("steersuite", "Run a SteerSuite test case and print its SteerSuite metrics and composite01 score",
           [](CLI::App& sub) {
             auto a = std::make_shared<SteersuiteArgs>();
             sub.add_option("testcase", a->testcase, "SteerSuite test case (XML)")->required();
             sub.add_option("--scene", a->scene, "Write the converted scene (JSON) here");
             sub.add_option("--steering", a->steering, "Steering: attention (default) or detour (DetourCrowd)")
                 ->check(CLI::IsMember({"attention", "detour"}));
             sub.add_option("--dump", a->dump, "Per-frame dump of the run (JSONL, docs/dump-format.md)");
             sub.add_option("--results", a->results, "Write the metrics as JSON here");
             sub.add_option("--max-seconds", a->maxSeconds, "Stop the run after this many simulated seconds (0: the time limit)")
                 ->check(CLI::NonNegativeNumber);
             sub.add_flag("--no-planner", a->noPlanner, "Attention mode: leave walking.planner off (walls avoided reactively only)");
             sub.add_flag("--no-crowd", a->noCrowd, "Attention mode: leave walking.crowd_steering off (one obstacle at a time, also in crowds)");
             sub.add_flag("--convert-only", a->convertOnly, "Only convert (and --scene); do not run");
             addCommonOptions(sub, a->common, kSeed);
             return [a] { return steersuite(*a); };
           });

}  // namespace
}  // namespace gp::cli
