// Fuzzes loadMesh for one format (GP_FUZZ_MESH_EXT: .obj .off .ply .gltf .glb): the input is written
// to a temporary file with that extension and loaded as the World loads an object's mesh. Bad input
// must end in gp::Error; a mesh that loads must be finite with indices inside its vertices.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "comms/error.h"
#include "world/mesh.h"

#ifndef GP_FUZZ_MESH_EXT
#error "define GP_FUZZ_MESH_EXT"
#endif

namespace {
// One file per process (libFuzzer's -jobs/-fork run several processes at once).
const std::string& tempPath() {
  static const std::string p = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/gp_fuzz_mesh_" + std::to_string(getpid()) + GP_FUZZ_MESH_EXT;
  }();
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = tempPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    const gp::MeshPtr m = gp::loadMesh(path);
    for (const auto& p : m->positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (uint32_t i : m->indices)
      if (i >= m->positions.size()) std::abort();
  } catch (const gp::Error&) {
  }
  std::remove(path.c_str());
  return 0;
}
