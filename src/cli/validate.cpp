// geppetto validate SCENE [--strict]
// Checks a scene file without running it: the same checks loadScene makes (exit 1 with the one-line
// error), plus a note for each asset file (mesh, motion, competence) that cannot be found, which
// is an error with --strict. Each competence that is found is read, and the invocation's parameter
// and contact names are checked against it as building the scene would (a misspelt slider name
// is an error); meshes and motions are read by whatever uses them, not here.
#include <filesystem>
#include <iostream>
#include <memory>

#include "agents/competence/competence_agent.h"
#include "cli/commands.h"
#include "comms/error.h"
#include "world/scene_file.h"

namespace gp::cli {
namespace {

struct ValidateArgs {
  std::string scene;
  bool strict = false;
  CommonOptions common;
};

int validate(const ValidateArgs& a) {
  const SceneDescription s = loadScene(a.scene);
  std::vector<std::pair<std::string, std::string>> assets;  // (JSON path, file as written)
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (s.objects[i].shape.kind == ShapeDesc::Mesh)
      assets.emplace_back("objects[" + std::to_string(i) + "].shape.mesh", s.objects[i].shape.mesh);
  for (size_t i = 0; i < s.actors.size(); ++i) {
    const std::string p = "actors[" + std::to_string(i) + "]";
    assets.emplace_back(p + ".walk", s.actors[i].walk);
    for (size_t j = 0; j < s.actors[i].play.size(); ++j)
      assets.emplace_back(p + ".play[" + std::to_string(j) + "].motion", s.actors[i].play[j].motion);
    for (size_t j = 0; j < s.actors[i].competences.size(); ++j)
      assets.emplace_back(p + ".competences[" + std::to_string(j) + "].file", s.actors[i].competences[j].file);
  }
  int missing = 0;
  for (const auto& [path, file] : assets) {
    std::error_code ec;
    if (std::filesystem::exists(resolveAssetPath(s, file), ec)) continue;
    ++missing;
    std::cerr << a.scene << ": " << path << ": " << (a.strict ? "" : "note: ") << "file '" << file
              << "' not found (looked beside the scene and in the repository)\n";
  }
  if (a.strict && missing) return kBadInput;
  for (size_t i = 0; i < s.actors.size(); ++i)
    for (size_t j = 0; j < s.actors[i].competences.size(); ++j) {
      const CompetenceInvocationDesc& d = s.actors[i].competences[j];
      std::error_code ec;
      if (!std::filesystem::exists(resolveAssetPath(s, d.file), ec)) continue;  // noted above
      try {
        checkInvocation(s, d, "actors[" + std::to_string(i) + "].competences[" + std::to_string(j) + "]");
      } catch (const Error& e) {
        throw Error(a.scene + ": " + e.what());
      }
    }
  std::cout << a.scene << ": ok: " << s.objects.size() << " objects, " << s.actors.size() << " actors, "
            << s.cameras.size() << " cameras, " << s.frames << " frames at " << s.fps << " fps\n";
  return kOk;
}

GP_COMMAND("validate", "Check a scene file and report the first problem", [](CLI::App& sub) {
  auto a = std::make_shared<ValidateArgs>();
  sub.add_option("scene", a->scene, "Scene file (JSON)")->required();
  sub.add_flag("--strict", a->strict, "Treat asset files that cannot be found as errors");
  addCommonOptions(sub, a->common, 0);
  return [a] { return validate(*a); };
});

}  // namespace
}  // namespace gp::cli
