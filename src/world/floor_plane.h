#pragma once
// The floor plane's coordinates: a world point's (x, z) in metres, and back at floor height (y = 0).
// One definition for the vision models and the navigation code, which all reason on the floor.
#include <glm/glm.hpp>

namespace gp {

inline glm::vec2 xz(glm::vec3 v) { return {v.x, v.z}; }
inline glm::vec3 flat(glm::vec2 v) { return {v.x, 0.0f, v.y}; }
// The floor direction to the left of f: (0, 1) -> (1, 0), since +x is the left of an actor facing +z.
inline glm::vec2 leftOf(glm::vec2 f) { return {f.y, -f.x}; }

}  // namespace gp
