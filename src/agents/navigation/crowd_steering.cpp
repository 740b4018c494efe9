#include "agents/navigation/crowd_steering.h"

#include <algorithm>
#include <cmath>

#include "agents/walking/planar_frame.h"

namespace gp {

namespace {
constexpr float kDeg = 3.14159265358979f / 180.0f;
// Right (negative) before left at each width, so that a tie goes to the right.
constexpr float kAngles[] = {0.0f,         -15.0f * kDeg, 15.0f * kDeg,  -30.0f * kDeg, 30.0f * kDeg,
                             -45.0f * kDeg, 45.0f * kDeg,  -60.0f * kDeg, 60.0f * kDeg,  -75.0f * kDeg,
                             75.0f * kDeg,  -90.0f * kDeg, 90.0f * kDeg,  -110.0f * kDeg, 110.0f * kDeg,
                             -135.0f * kDeg, 135.0f * kDeg};
}  // namespace

std::span<const float> crowdCandidateAngles() { return kAngles; }

float crowdContactTime(glm::vec2 r, glm::vec2 v, float reach, float horizon) {
  // |r - v t| = reach: a t^2 - 2 b t + c = 0 with a = v.v, b = r.v, c = r.r - reach^2.
  const float c = glm::dot(r, r) - reach * reach;
  const float b = glm::dot(r, v);
  if (c <= 0) return b > 0 ? 0.0f : horizon;  // inside: going deeper, or on the way out
  const float a = glm::dot(v, v);
  if (a < 1e-8f || b <= 0) return horizon;  // no relative motion, or moving apart
  const float disc = b * b - a * c;
  if (disc <= 0) return horizon;  // passes outside the reach
  const float t = (b - std::sqrt(disc)) / a;
  return std::clamp(t, 0.0f, horizon);
}

CrowdChoice chooseCrowdHeading(glm::vec2 at, float radius, glm::vec2 way, float speed, glm::vec2 velocity,
                               std::span<const CrowdNeighbour> neighbours, std::span<const Footprint> footprints,
                               std::span<const glm::vec2> footprintVelocities, const std::function<bool(glm::vec2)>& walkable,
                               const CrowdSteeringParams& prm) {
  const float vmax = std::max(speed, 1e-3f);
  const float horizon = std::max(prm.horizon, 1e-2f);
  const int steps = std::clamp(prm.steps, 2, 50);
  const glm::vec2 desired = way * speed;
  // The soonest contact of the actor moving at `vc` (m/s) over the horizon.
  auto clearFor = [&](glm::vec2 vc) {
    float tmin = horizon;
    for (const CrowdNeighbour& n : neighbours) {
      // A reciprocal neighbour is expected to take half the avoiding: the actor's share of the
      // relative velocity is doubled against its present one (DetourCrowd's and RVO's form).
      const glm::vec2 mine = n.reciprocal ? 2.0f * vc - velocity : vc;
      tmin = std::min(tmin, crowdContactTime(n.position - at, mine - n.velocity, radius + n.radius + prm.room, tmin));
      if (tmin <= 0) return 0.0f;
    }
    for (size_t i = 0; i < footprints.size(); ++i) {
      const Footprint& f = footprints[i];
      const glm::vec2 v = vc - (i < footprintVelocities.size() ? footprintVelocities[i] : glm::vec2(0.0f));
      const float d0 = f.distanceTo(at);
      // A box already within reach (standing against a wall) only counts when the walk goes deeper.
      const float reach = std::min(radius + prm.room, d0 - 0.01f);
      for (int k = 1; k <= steps; ++k) {
        const float t = horizon * static_cast<float>(k) / static_cast<float>(steps);
        if (t >= tmin) break;
        if (f.distanceTo(at + v * t) < reach) {
          tmin = horizon * static_cast<float>(k - 1) / static_cast<float>(steps);
          break;
        }
      }
      if (tmin <= 0) return 0.0f;
    }
    if (walkable && glm::dot(vc, vc) > 1e-6f) {
      for (int k = 1; k <= steps; ++k) {
        const float t = horizon * static_cast<float>(k) / static_cast<float>(steps);
        if (t >= tmin) break;
        if (!walkable(at + vc * t)) {
          tmin = horizon * static_cast<float>(k - 1) / static_cast<float>(steps);
          break;
        }
      }
    }
    return tmin;
  };
  auto costOf = [&](glm::vec2 vc, float clear, float angle) {
    return prm.wayWeight * glm::length(vc - desired) / vmax + prm.currentWeight * glm::length(vc - velocity) / vmax +
           prm.contactWeight / (0.1f + clear / horizon) + (angle > 0 ? prm.rightWeight * angle : 0.0f);
  };
  CrowdChoice best;
  best.stop = true;
  best.heading = way;
  best.clearTime = clearFor(glm::vec2(0.0f));
  best.cost = costOf(glm::vec2(0.0f), best.clearTime, 0.0f);
  for (float a : kAngles) {
    const glm::vec2 h = rotateYaw(way, a);
    const glm::vec2 vc = h * speed;
    const float clear = clearFor(vc);
    const float cost = costOf(vc, clear, a);
    if (cost < best.cost - 1e-6f) {
      best.stop = false;
      best.angle = a;
      best.heading = h;
      best.clearTime = clear;
      best.cost = cost;
    }
  }
  return best;
}

}  // namespace gp
