#pragma once
// Peripheral vision: a point is in the visual field when it lies within 90 degrees of the centre
// of gaze (the attention manager's periphery test, thesis 3.5.1 and 4.4.6).
#include <glm/glm.hpp>
#include <optional>

namespace gp::vision {

// Half angle of the visual field about the centre of gaze, degrees.
constexpr float kPeripheryHalfAngleDeg = 90.0f;

// Angle (degrees, [0, 180]) between the gaze direction and the direction from the eye to `point`;
// empty when the point is at the eye. Throws gp::Error if an input is NaN or infinite or the gaze
// direction is zero.
std::optional<float> angleFromGazeDeg(glm::vec3 eye, glm::vec3 gazeDir, glm::vec3 point);

// True when `point` is within `halfAngleDeg` (degrees, [0, 180], default 90) of the centre of
// gaze; a point at the eye counts as seen.
bool inPeripheralVision(glm::vec3 eye, glm::vec3 gazeDir, glm::vec3 point, float halfAngleDeg = kPeripheryHalfAngleDeg);

}  // namespace gp::vision
