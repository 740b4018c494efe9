#pragma once
// A triangle mesh as the renderer and the picker see it: positions, normals and indices in the
// mesh's own frame (metres). Meshes are immutable and shared: build one per shape (a box, a
// bone's segment) and point every DrawItem that shows it at the same MeshPtr; the renderer
// uploads it once and frees the GPU copy when the last pointer goes.
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace gp::render {

struct MeshData {
  std::vector<glm::vec3> positions;  // metres, mesh frame
  std::vector<glm::vec3> normals;    // unit; empty = computed (area-weighted smooth normals)
  std::vector<uint32_t> indices;     // triangles, counter-clockwise seen from outside
};

class Mesh {
 public:
  // Validates (index range, triangle count, finite values, normals size); throws gp::Error
  // naming `name` and the reason.
  explicit Mesh(MeshData data, std::string name = "mesh");
  // Unique for the process lifetime; keys the renderer's GPU cache. Not an address, and not
  // used for anything that affects simulation results.
  uint64_t id() const { return id_; }
  const MeshData& data() const { return data_; }
  const std::string& name() const { return name_; }
  size_t triangleCount() const { return data_.indices.size() / 3; }
  glm::vec3 boundsMin() const { return min_; }
  glm::vec3 boundsMax() const { return max_; }

 private:
  MeshData data_;
  std::string name_;
  uint64_t id_;
  glm::vec3 min_{0.0f}, max_{0.0f};
};
using MeshPtr = std::shared_ptr<const Mesh>;

// Primitive shapes, centred on the origin, flat-shaded where they have edges.
MeshPtr makeBox(glm::vec3 halfExtents);                            // metres
MeshPtr makeSphere(float radius, int slices = 24, int stacks = 12);  // metres
// Axis along +y from y=0 to y=height.
MeshPtr makeCylinder(float radius, float height, int slices = 24);

}  // namespace gp::render
