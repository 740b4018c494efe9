#include "world/vision/projectile.h"

#include <cmath>

#include "comms/error.h"
#include "world/vision/oriented_box.h"

namespace gp::vision {

void validate(const Launch& l) {
  requireFinite(l.from, "launch: from");
  requireFinite(l.speed, "launch: speed");
  requireFinite(l.elevationDeg, "launch: elevation");
  requireFinite(l.azimuthDeg, "launch: azimuth");
  requireFinite(l.drag, "launch: drag");
  requireFinite(l.gravity, "launch: gravity");
  if (!(l.speed > 0.0f && l.speed <= 100.0f)) throw Error("launch: speed must be in (0, 100] m/s");
  if (l.elevationDeg < -90.0f || l.elevationDeg > 90.0f) throw Error("launch: elevation must be in [-90, 90] degrees");
  if (l.drag < 0.0f || l.drag > 1.0f) throw Error("launch: drag must be in [0, 1] per metre");
  if (!(l.gravity > 0.0f && l.gravity <= 100.0f)) throw Error("launch: gravity must be in (0, 100] m/s^2");
}

glm::vec3 launchVelocity(const Launch& l) {
  const float e = glm::radians(l.elevationDeg), a = glm::radians(l.azimuthDeg);
  return l.speed * glm::vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a));
}

glm::vec3 dragFreePosition(const Launch& l, float t) {
  return l.from + launchVelocity(l) * t - glm::vec3(0.0f, 0.5f * l.gravity * t * t, 0.0f);
}

glm::vec3 projectileAcceleration(glm::vec3 v, float drag, float gravity) {
  return glm::vec3(0.0f, -gravity, 0.0f) - drag * glm::length(v) * v;
}

BallState stepProjectile(const BallState& s, float dt, float drag, float g) {
  auto acc = [&](glm::vec3 v) { return projectileAcceleration(v, drag, g); };
  const glm::vec3 k1v = acc(s.velocity), k1p = s.velocity;
  const glm::vec3 k2v = acc(s.velocity + 0.5f * dt * k1v), k2p = s.velocity + 0.5f * dt * k1v;
  const glm::vec3 k3v = acc(s.velocity + 0.5f * dt * k2v), k3p = s.velocity + 0.5f * dt * k2v;
  const glm::vec3 k4v = acc(s.velocity + dt * k3v), k4p = s.velocity + dt * k3v;
  BallState n;
  n.position = s.position + (dt / 6.0f) * (k1p + 2.0f * k2p + 2.0f * k3p + k4p);
  n.velocity = s.velocity + (dt / 6.0f) * (k1v + 2.0f * k2v + 2.0f * k3v + k4v);
  return n;
}

glm::vec3 predictPosition(const BallState& s, glm::vec3 a, float t) { return s.position + s.velocity * t + 0.5f * a * t * t; }

std::optional<HeightCrossing> descendingCrossing(const Launch& l, float y, float dt, float maxTime) {
  validate(l);
  requireFinite(y, "descending crossing: height");
  if (!(dt > 0.0f) || !(maxTime > 0.0f)) throw Error("descending crossing: dt and max time must be > 0");
  BallState s{l.from, launchVelocity(l)};
  bool above = s.position.y > y;
  for (float t = 0.0f; t < maxTime; t += dt) {
    const BallState n = stepProjectile(s, dt, l.drag, l.gravity);
    if (n.position.y > y) above = true;
    if (above && s.position.y >= y && n.position.y < y) {
      const float f = (s.position.y - y) / (s.position.y - n.position.y);  // denominator > 0 here
      return HeightCrossing{t + f * dt, s.position + f * (n.position - s.position)};
    }
    s = n;
  }
  return std::nullopt;
}

}  // namespace gp::vision
