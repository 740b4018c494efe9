#pragma once
// The vision algorithms (src/world/vision, pure functions over plain geometry) applied to the
// World's objects: an object's oriented box, and the occlusion test of 3.4.4 against the world's
// occluding objects near the line of sight (found through the spatial grid, so the cost does not
// grow with the size of the world).
#include <vector>

#include "world/vision/occlusion_test.h"
#include "world/world.h"

namespace gp {

// The object's bounding box in the world at the current frame (halfExtents at least 1 mm).
vision::OrientedBox orientedBoxOf(const PhysicalObject& o);

struct Visibility {
  bool visible = true;
  vision::OcclusionResult result;
  const PhysicalObject* occluder = nullptr;  // the object that fully occludes, if one does
};

// Is `target` visible from `eye`? Only objects flagged occluding take part, never the target
// itself nor `viewer` (the looking actor's own body, may be null).
Visibility testVisibility(const World& w, const glm::vec3& eye, const PhysicalObject& target,
                          const PhysicalObject* viewer = nullptr);

}  // namespace gp
