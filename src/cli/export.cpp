// geppetto export SCENE --bvh OUT.bvh [--actor ID] | --gltf OUT.gltf|OUT.glb
//                      [--frames N|A:B] [--seed S] [--set PATH=VALUE ...]
// Writes the final animation of a scene: one actor's mannequin as BVH (world coordinates, the
// scene's frame rate, one frame per scene frame), or the whole animated scene as glTF 2.0
// (src/agents/body/scene_export.h). Both may be given in one run.
#include <iostream>

#include "agents/body/scene_export.h"
#include "agents/scene/document.h"
#include "cli/commands.h"

namespace gp::cli {
namespace {

struct ExportArgs {
  std::string scene;
  std::string bvh;
  std::string gltf;
  std::string actor;
  CommonOptions common;
};

int exportScene(const ExportArgs& a) {
  if (a.bvh.empty() && a.gltf.empty()) {
    std::cerr << "geppetto export: give --bvh OUT.bvh (with --actor ID) or --gltf OUT.gltf|OUT.glb\n";
    return kUsage;
  }
  SimulationOptions opts;
  opts.seed = a.common.seed;
  opts.sets = a.common.sets;
  const auto doc = Document::open(a.scene, opts);  // with the viewer's saved edits
  const SceneDescription& scene = doc->scene();
  Simulation& sim = doc->sim();
  const auto [first, last] = parseFrames(a.common.frames, scene.frames);
  if (!a.bvh.empty()) {
    std::string actor = a.actor;
    if (actor.empty()) {
      if (sim.actors().size() != 1) {
        std::cerr << "geppetto export: --bvh needs --actor ID (the scene has " << sim.actors().size() << " actors)\n";
        return kUsage;
      }
      actor = sim.actors().front()->id();
    }
    saveActorBvh(sim, actor, a.bvh, first, last);
    std::cout << a.bvh << ": actor '" << actor << "', " << (last - first + 1) << " frames at " << scene.fps << " fps\n";
  }
  if (!a.gltf.empty()) {
    GltfExportOptions o;
    o.first = first;
    o.last = last;
    saveSceneGltf(sim, a.gltf, o);
    std::cout << a.gltf << ": " << sim.actors().size() << " actors, " << (last - first + 1) << " frames at " << scene.fps << " fps\n";
  }
  return kOk;
}

GP_COMMAND("export", "Write a scene's final animation as BVH (one actor) or glTF (the whole scene)", [](CLI::App& sub) {
  auto a = std::make_shared<ExportArgs>();
  sub.add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub.add_option("--bvh", a->bvh, "Write the actor's mannequin animation to this BVH file");
  sub.add_option("--actor", a->actor, "The actor exported as BVH (default: the only actor)");
  sub.add_option("--gltf", a->gltf, "Write the whole animated scene to this .gltf or .glb file");
  addCommonOptions(sub, a->common, kFrames | kSeed | kSet);
  return [a] { return exportScene(*a); };
});

}  // namespace
}  // namespace gp::cli
