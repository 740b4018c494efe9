#pragma once
// PlanarFrame: a position on the floor (x, z in metres) and a yaw about +y (radians, +left, 0 =
// facing +z). Ground, the step planner and the walk generator move feet and actors in this plane.
#include <cmath>

#include <glm/glm.hpp>

namespace gp {

// Angle wrapped into (-pi, pi].
inline float wrapAngle(float a) {
  if (!std::isfinite(a)) return 0.0f;
  constexpr float kPi = 3.14159265358979f;
  a = std::fmod(a + kPi, 2.0f * kPi);
  if (a <= 0) a += 2.0f * kPi;
  return a - kPi;
}

// (x, z) rotated by yaw about +y: (0, 1) -> (sin yaw, cos yaw).
inline glm::vec2 rotateYaw(glm::vec2 v, float yaw) {
  const float c = std::cos(yaw), s = std::sin(yaw);
  return {v.x * c + v.y * s, -v.x * s + v.y * c};
}
// Yaw of a floor direction (dx, dz).
inline float yawOf(glm::vec2 d) { return std::atan2(d.x, d.y); }

struct PlanarFrame {
  glm::vec2 p{0.0f};  // metres (x, z)
  float yaw = 0.0f;   // radians
  glm::vec2 apply(glm::vec2 q) const { return rotateYaw(q, yaw) + p; }
  PlanarFrame operator*(const PlanarFrame& b) const { return {apply(b.p), wrapAngle(yaw + b.yaw)}; }
  PlanarFrame inverse() const { return {-rotateYaw(p, -yaw), wrapAngle(-yaw)}; }
};

}  // namespace gp
