#pragma once
// The plain geometry the vision algorithms take: an oriented box given by the point it stands on,
// its orientation and its half extents, and its footprint on the ground. Kept free of the World's
// object classes so the algorithms stay pure functions the World (or a test) can call directly.
#include <array>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace gp::vision {

// An oriented box. `position` is the centre of its bottom face (the point it stands on), in world
// metres, y up; the box spans local y from 0 to 2*halfExtents.y above it.
struct OrientedBox {
  glm::vec3 position{0.0f};                        // m, centre of the bottom face
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};   // local -> world rotation (unit quaternion)
  glm::vec3 halfExtents{0.5f};                     // m, (half width x, half height y, half depth z), each > 0

  // A box turned by `yawDeg` about +y (positive from +z towards +x).
  static OrientedBox fromYaw(glm::vec3 position, float yawDeg, glm::vec3 halfExtents);

  std::array<glm::vec3, 8> corners() const;  // world positions of the 8 corners
  glm::vec3 centre() const;                  // world position of the box's centre
  float bottomY() const;                     // lowest corner's y, m
  float topY() const;                        // highest corner's y, m
};

// Throws gp::Error naming `what` when the box has a non-finite number, a non-unit (or zero)
// quaternion, or a half extent that is not > 0.
void validate(const OrientedBox& box, const char* what);

// A small convex polygon in the ground plane; a point is (x, z) of the world.
struct Polygon2 {
  static constexpr int kCapacity = 16;
  std::array<glm::vec2, kCapacity> p{};
  int n = 0;
};

// The box's footprint: the convex hull of its corners projected onto the ground (x, z),
// counter-clockwise in the (x, z) plane.
Polygon2 footprint(const OrientedBox& box);

// Throws gp::Error naming `what` if any component is NaN or infinite.
void requireFinite(glm::vec3 v, const char* what);
void requireFinite(float v, const char* what);

// Wraps an angle in degrees to (-180, 180].
float wrapDegrees(float deg);

// Yaw of a horizontal direction (x, z), degrees from +z towards +x; 0 for a zero vector.
float yawOfDeg(glm::vec2 dirXZ);

}  // namespace gp::vision
