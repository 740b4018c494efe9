// geppetto simulate SCENE [--frames N|A:B] [--seed S] [--set PATH=VALUE ...] --dump OUT.jsonl
// Runs a scene headlessly and writes one JSON object per frame (docs/dump-format.md).
#include <fstream>
#include <iostream>

#include "agents/scene/document.h"
#include "agents/scene/simulation.h"
#include "cli/commands.h"
#ifdef GEPPETTO_HAVE_GUI
#include "gui/render/progress_bar.h"
#endif

namespace gp::cli {
namespace {

struct SimulateArgs {
  std::string scene;
  std::string dump;
  CommonOptions common;
};

int simulate(const SimulateArgs& a) {
  SimulationOptions opts;
  opts.seed = a.common.seed;
  opts.sets = a.common.sets;
  const auto doc = Document::open(a.scene, opts);  // with the viewer's saved edits
  const SceneDescription& scene = doc->scene();
  Simulation& sim = doc->sim();
  const auto [first, last] = parseFrames(a.common.frames, scene.frames);
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!a.dump.empty() && a.dump != "-") {
    file.open(a.dump, std::ios::binary | std::ios::trunc);
    if (!file) throw Error(a.dump + ": cannot open the dump file for writing");
    out = &file;
  }
#ifdef GEPPETTO_HAVE_GUI
  // On stderr: stdout may be the dump. Quiet when stderr is not a terminal.
  render::ProgressBar bar("simulate", last - first + 1, stderr);
#endif
  for (int f = first; f <= last; ++f) {
    sim.timeline().goTo(f);
    if (!a.dump.empty()) *out << sim.frameRecord().dump() << '\n';
#ifdef GEPPETTO_HAVE_GUI
    bar.update(f - first + 1);
#endif
  }
#ifdef GEPPETTO_HAVE_GUI
  bar.finish();
#endif
  out->flush();
  if (!*out) throw Error(a.dump + ": writing the dump failed");
  return kOk;
}

GP_COMMAND("simulate", "Run a scene headlessly and write the per-frame dump", [](CLI::App& sub) {
  auto a = std::make_shared<SimulateArgs>();
  sub.add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub.add_option("--dump", a->dump, "Write one JSON object per frame to this file ('-' for stdout)");
  addCommonOptions(sub, a->common, kFrames | kSeed | kSet);
  return [a] { return simulate(*a); };
});

}  // namespace
}  // namespace gp::cli
