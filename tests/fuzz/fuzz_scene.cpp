// Fuzzes the scene loader (parseSceneText: the JSON text of a scene file). Bad input must end in
// gp::Error; anything else (a crash, a sanitizer report, another exception) is a finding. A scene
// that loads must also survive the round trip that saving relies on: its canonical JSON parses
// back to the same canonical JSON.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "comms/error.h"
#include "world/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gp::SceneDescription scene;
  try {
    scene = gp::parseSceneText(text, "fuzz.json");
  } catch (const gp::Error&) {
    return 0;
  }
  const nlohmann::json once = gp::sceneToJson(scene);
  const nlohmann::json twice = gp::sceneToJson(gp::parseScene(once, "round-trip.json"));
  if (once != twice) {
    std::fprintf(stderr, "round trip changed the scene:\n%s\n%s\n", once.dump().c_str(), twice.dump().c_str());
    std::abort();
  }
  return 0;
}
