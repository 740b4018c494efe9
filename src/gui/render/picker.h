#pragma once
// Picking with Embree 3: ray casts against the same triangle meshes, placed by the same model
// matrices, that the renderer draws. Build it from a RenderScene (cheap for the scenes the
// viewer shows; rebuild when the scene changes, e.g. on each click), then ask what is under a
// pixel.
#include <cstdint>
#include <memory>
#include <optional>

#include "gui/render/render_scene.h"

namespace gp::render {

struct PickHit {
  size_t itemIndex = 0;  // index into the RenderScene's items
  uint32_t pickId = 0;   // that item's pickId (never 0: unpickable items are skipped)
  glm::vec3 point{0.0f};   // world position of the hit, metres
  glm::vec3 normal{0.0f};  // unit geometric normal at the hit, world frame
  float distance = 0.0f;   // metres along the ray
};

class Picker {
 public:
  Picker();
  ~Picker();
  Picker(const Picker&) = delete;
  Picker& operator=(const Picker&) = delete;

  // Replaces the geometry with the scene's items that have pickId != 0.
  void build(const RenderScene& scene);
  // Nearest hit along the ray, if any.
  std::optional<PickHit> intersect(const Ray& ray) const;
  // Nearest hit under a pixel (top-left origin) of a viewport seen through `camera`.
  std::optional<PickHit> pick(const Camera& camera, glm::vec2 pixel, glm::ivec2 viewport) const;
  size_t triangleCount() const { return triangles_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t triangles_ = 0;
};

}  // namespace gp::render
