#pragma once
// Object meshes: built as OpenMesh triangle meshes (primitives) or loaded with OpenMesh (OBJ, OFF,
// PLY) or tinygltf (glTF, GLB), then flattened into MeshData for the renderer, Embree picking and
// bounding boxes. Every mesh is placed so that the centre of the bottom of its bounding box is at
// the origin: an object's position is the point it stands on.
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

namespace gp {

struct MeshData {
  std::vector<glm::vec3> positions;  // metres, object frame
  std::vector<glm::vec3> normals;    // unit, per vertex
  std::vector<uint32_t> indices;     // three per triangle
  glm::vec3 bboxMin{0}, bboxMax{0};  // object frame
  size_t triangles() const { return indices.size() / 3; }
};
using MeshPtr = std::shared_ptr<const MeshData>;

// Primitives. Sizes in metres, each > 0 (throws gp::Error otherwise).
MeshPtr makeBox(const glm::vec3& size);                      // width x, height y, depth z
MeshPtr makeCylinder(float radius, float height, int segments = 24);
MeshPtr makeSphere(float radius, int rings = 12, int segments = 24);
// Loads OBJ, OFF, PLY (OpenMesh) or glTF/GLB (tinygltf). Throws gp::Error naming the file and why.
MeshPtr loadMesh(const std::string& path);

}  // namespace gp
