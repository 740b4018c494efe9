#pragma once
// WalkRequest: what another agent (a competence, the GUI) asks the navigation agent to do - walk to
// a floor point and, optionally, turn to a heading there. Carried by the transient comm
// actors.<id>.walk.request (every write is one request; the last one written in a frame wins). A
// request replaces the actor's whole path: the scene's remaining destinations are dropped.
// The navigation agent answers through actors.<id>.walk.{walking, arrived, planted}.
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>

namespace gp {

// Laid out without implicit padding (24 bytes, every byte a field), so snapshots are bit-exact.
struct WalkRequest {
  glm::vec3 position{0.0f};  // m, world: the floor point to walk to (y is ignored)
  float yawDeg = 0.0f;       // deg, heading to face at the end (about +y from +z towards +x)
  int32_t faceAtEnd = 0;     // 1: turn to yawDeg on arrival; 0: stop facing the way it came
  int32_t requester = 0;     // the requester's own number (free; echoed nowhere, for debugging)
  bool operator==(const WalkRequest&) const = default;
  bool finite() const {
    return std::isfinite(position.x) && std::isfinite(position.y) && std::isfinite(position.z) && std::isfinite(yawDeg);
  }
};
static_assert(sizeof(WalkRequest) == 24, "no implicit padding");

}  // namespace gp
