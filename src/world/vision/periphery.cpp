#include "world/vision/periphery.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"
#include "world/vision/oriented_box.h"

namespace gp::vision {
namespace {

// The input checks both tests make first; returns the unit gaze direction.
glm::vec3 checkedGaze(glm::vec3 eye, glm::vec3 gazeDir, glm::vec3 point) {
  requireFinite(eye, "periphery: eye");
  requireFinite(gazeDir, "periphery: gaze direction");
  requireFinite(point, "periphery: point");
  const float g = glm::length(gazeDir);
  if (!(g > 1e-12f)) throw Error("periphery: gaze direction is zero");
  return gazeDir / g;
}

}  // namespace

std::optional<float> angleFromGazeDeg(glm::vec3 eye, glm::vec3 gazeDir, glm::vec3 point) {
  const glm::vec3 u = checkedGaze(eye, gazeDir, point);
  const glm::vec3 r = point - eye;
  const float d = glm::length(r);
  if (d <= 1e-6f) return std::nullopt;
  // atan2 of |cross| and dot is accurate at every angle (acos loses precision near 0 and 180).
  const glm::vec3 v = r / d;
  return glm::degrees(std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v)));
}

bool inPeripheralVision(glm::vec3 eye, glm::vec3 gazeDir, glm::vec3 point, float halfAngleDeg) {
  requireFinite(halfAngleDeg, "periphery: half angle");
  if (halfAngleDeg < 0.0f || halfAngleDeg > 180.0f) throw Error("periphery: half angle must be in [0, 180] degrees");
  if (halfAngleDeg == 90.0f) {
    // The usual visual field: the sign of the cosine decides, unless the point is within a
    // hair (0.06 degrees) of the boundary, where the exact angle below does. Same checks first.
    const glm::vec3 u = checkedGaze(eye, gazeDir, point);
    const glm::vec3 r = point - eye;
    const float d = glm::length(r);
    if (d <= 1e-6f) return true;
    const float c = glm::dot(u, r / d);
    if (c > 1e-3f) return true;
    if (c < -1e-3f) return false;
  }
  const auto a = angleFromGazeDeg(eye, gazeDir, point);
  return !a || *a <= halfAngleDeg;
}

}  // namespace gp::vision
