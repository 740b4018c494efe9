#include "agents/navigation/obstacle_avoidance.h"

#include <algorithm>
#include <cmath>

#include "agents/walking/planar_frame.h"
#include "world/floor_plane.h"

namespace gp {

float Footprint::halfWidthAlong(glm::vec2 d) const {
  const glm::vec2 ax = rotateYaw({1, 0}, yaw), az = rotateYaw({0, 1}, yaw);
  return halfSize.x * std::fabs(glm::dot(ax, d)) + halfSize.y * std::fabs(glm::dot(az, d));
}

float Footprint::distanceTo(glm::vec2 p) const {
  const glm::vec2 l = rotateYaw(p - centre, -yaw);
  const float dx = std::max(std::fabs(l.x) - halfSize.x, 0.0f), dz = std::max(std::fabs(l.y) - halfSize.y, 0.0f);
  return std::sqrt(dx * dx + dz * dz);
}

Footprint footprintOf(glm::vec3 position, const glm::quat& orientation, glm::vec3 lo, glm::vec3 hi) {
  const glm::vec3 f = orientation * glm::vec3(0, 0, 1);
  Footprint fp;
  fp.yaw = std::atan2(f.x, f.z);
  const glm::vec3 c = position + orientation * (0.5f * (lo + hi));
  fp.centre = {c.x, c.z};
  fp.halfSize = glm::max(glm::vec2(0.5f * (hi.x - lo.x), 0.5f * (hi.z - lo.z)), glm::vec2(1e-3f));
  return fp;
}

CollisionKind classifyCollision(glm::vec2 forward, glm::vec2 toObstacle, glm::vec2 v) {
  const float speed = glm::length(v);
  if (speed < kStillSpeed) {
    const float d = glm::length(toObstacle);
    if (d < 1e-6f) return CollisionKind::Frontal;
    const float c = glm::dot(forward, toObstacle) / d;
    return c >= std::cos(glm::radians(45.0f)) ? CollisionKind::Frontal : CollisionKind::SideOn;
  }
  const float c = glm::dot(forward, v) / speed;  // -1: coming straight back at the actor
  return c <= -std::cos(glm::radians(kFrontalAngleDeg)) ? CollisionKind::Frontal : CollisionKind::SideOn;
}

int chooseSide(glm::vec2 forward, glm::vec2 toObstacle, glm::vec2 v, float rightBias, double u) {
  const glm::vec2 left = leftOf(forward);
  const float across = glm::dot(v, left);
  if (std::fabs(across) >= kStillSpeed) return across > 0 ? -1 : +1;  // behind it: against its motion
  const float lateral = glm::dot(toObstacle, left);
  if (std::fabs(lateral) >= kAlignedWidth) return lateral > 0 ? -1 : +1;  // the shorter way round
  return u < rightBias ? -1 : +1;
}

Approach closestApproach(glm::vec2 r, glm::vec2 v) {
  const float vv = glm::dot(v, v);
  Approach a;
  a.time = vv > 1e-9f ? std::max(0.0f, -glm::dot(r, v) / vv) : 0.0f;
  a.distance = glm::length(r + v * a.time);
  return a;
}

bool goesFirst(glm::vec2 me, glm::vec2 f1, glm::vec2 other, glm::vec2 f2, bool meFirstOnTie) {
  auto cross = [](glm::vec2 a, glm::vec2 b) { return a.x * b.y - a.y * b.x; };
  const float l1 = glm::length(f1), l2 = glm::length(f2);
  if (l1 < 1e-6f || l2 < 1e-6f) return true;
  f1 /= l1;
  f2 /= l2;
  const float sine = cross(f1, f2);
  if (std::fabs(sine) < 0.2f) return true;
  // me + s1 f1 = other + s2 f2: each one's distance to the crossing point along its facing.
  const glm::vec2 d = other - me;
  const float s1 = cross(d, f2) / sine, s2 = cross(d, f1) / sine;
  if (s1 < 0 || s2 < 0) return true;
  if (s1 < s2 - kPriorityTie) return true;
  if (s2 < s1 - kPriorityTie) return false;
  return meFirstOnTie;
}

Detour detourPoints(glm::vec2 actor, glm::vec2 forward, const Footprint& o, int side, float bodyRadius, float clearance) {
  const glm::vec2 left = leftOf(forward);
  const float s = side >= 0 ? 1.0f : -1.0f;
  const float half = o.halfWidthAlong(left);
  const float depth = o.halfWidthAlong(forward);
  const float along = glm::dot(o.centre - actor, forward);
  const float lateral = glm::dot(o.centre - actor, left) + s * (half + bodyRadius + clearance);
  Detour d;
  if (depth > 0.3f) {
    d.points[0] = actor + forward * (along - depth) + left * lateral;
    d.points[1] = actor + forward * (along + depth) + left * lateral;
    d.count = 2;
  } else {
    d.points[0] = actor + forward * along + left * lateral;
    d.count = 1;
  }

  return d;
}

}  // namespace gp
