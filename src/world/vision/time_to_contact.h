#pragma once
// Time-to-contact (thesis 3.5.1, after Lee): TTC = D / V, D the distance between the observer and
// the object and V the speed at which that distance shrinks, so a receding object has a negative
// TTC. Also Lee's body-scaled measures: an obstacle's height in leg lengths and a distance in
// stride lengths. Every result is finite: there is no NaN and no infinity.
#include <glm/glm.hpp>
#include <optional>

namespace gp::vision {

struct TimeToContact {
  float distance = 0.0f;         // D, m (>= 0)
  float closingSpeed = 0.0f;     // V, m/s: rate at which D shrinks; negative when receding
  std::optional<float> seconds;  // D / V, s; negative when receding; empty when V is (near) zero
                                 // (the contact never comes: null in dumps); 0 when D is (near) zero
};

// Below this closing speed (m/s) the time to contact does not exist.
constexpr float kMinClosingSpeed = 1e-6f;
// Below this distance (m) the object is in contact: TTC 0.
constexpr float kContactDistance = 1e-5f;

// TTC between an observer and an object, from positions (m) and velocities (m/s). Throws gp::Error
// if any input is NaN or infinite.
TimeToContact timeToContact(glm::vec3 observer, glm::vec3 observerVelocity, glm::vec3 object, glm::vec3 objectVelocity);

// Lee's body-scaled measures. Throw gp::Error when an input is NaN or infinite, or the body length
// is not > 0.
float heightInLegLengths(float height, float legLength);          // obstacle height (m) / leg length (m)
float distanceInStrides(float distance, float strideLength);      // distance (m) / stride length (m)
// A TTC measured in steps of `stepDuration` seconds (> 0): empty when the TTC is empty.
std::optional<float> timeInSteps(const TimeToContact& ttc, float stepDuration);

}  // namespace gp::vision
