#include "world/vision/time_to_contact.h"

#include <cmath>
#include <string>

#include "comms/error.h"
#include "world/vision/oriented_box.h"

namespace gp::vision {

TimeToContact timeToContact(glm::vec3 observer, glm::vec3 observerVelocity, glm::vec3 object, glm::vec3 objectVelocity) {
  requireFinite(observer, "time to contact: observer position");
  requireFinite(observerVelocity, "time to contact: observer velocity");
  requireFinite(object, "time to contact: object position");
  requireFinite(objectVelocity, "time to contact: object velocity");
  TimeToContact t;
  const glm::vec3 r = object - observer;
  t.distance = glm::length(r);
  if (t.distance <= kContactDistance) {
    t.distance = 0.0f;
    t.seconds = 0.0f;  // already in contact; the line of sight (and so V) has no direction
    return t;
  }
  // dD/dt = (v_obj - v_obs) . r / D; the closing speed is its negative.
  t.closingSpeed = -glm::dot(objectVelocity - observerVelocity, r) / t.distance;
  if (std::abs(t.closingSpeed) >= kMinClosingSpeed) {
    const float s = t.distance / t.closingSpeed;
    if (std::isfinite(s)) t.seconds = s;
  }
  return t;
}

namespace {
float ratio(float value, float unit, const char* what, const char* unitName) {
  requireFinite(value, what);
  requireFinite(unit, unitName);
  if (!(unit > 0.0f)) throw Error(std::string(unitName) + ": must be > 0");
  return value / unit;
}
}  // namespace

float heightInLegLengths(float height, float legLength) {
  return ratio(height, legLength, "body-scaled height: height", "body-scaled height: leg length");
}

float distanceInStrides(float distance, float strideLength) {
  return ratio(distance, strideLength, "body-scaled distance: distance", "body-scaled distance: stride length");
}

std::optional<float> timeInSteps(const TimeToContact& ttc, float stepDuration) {
  requireFinite(stepDuration, "time in steps: step duration");
  if (!(stepDuration > 0.0f)) throw Error("time in steps: step duration must be > 0");
  if (!ttc.seconds) return std::nullopt;
  return *ttc.seconds / stepDuration;
}

}  // namespace gp::vision
