// geppetto author-motions [--out DIR]: regenerates the project's own motion clips (walk, drink,
// catch, place) with the procedural authoring tool of src/mannequin/motion_author.h, writing
// NAME.bvh and its contact sidecar NAME.json (default folder: motions/ in the source tree).
#include <iostream>

#include "cli/commands.h"
#include "comms/error.h"
#include "mannequin/motion_author.h"

namespace gp::cli {
namespace {

GP_COMMAND("author-motions", "Regenerate the project's own motions (walk, drink, catch, place) as BVH + JSON", [](CLI::App& sub) {
  auto dir = std::make_shared<std::string>(std::string(GEPPETTO_SOURCE_DIR) + "/motions");
  sub.add_option("--out", *dir, "Folder to write NAME.bvh and NAME.json into");
  return [dir]() -> int {
    try {
      for (const auto& f : writeAuthoredMotions(*dir)) std::cout << f << "\n";
    } catch (const Error& e) {
      std::cerr << "geppetto author-motions: " << e.what() << "\n";
      return kBadInput;
    }
    return kOk;
  };
});

}  // namespace
}  // namespace gp::cli
