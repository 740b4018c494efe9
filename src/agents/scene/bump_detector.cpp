#include "agents/scene/bump_detector.h"

#include <algorithm>

namespace gp {

BumpDetector::BumpDetector(Actor& actor, World& world, EventLog& log)
    : Agent("bump." + actor.id()), actor_(actor), world_(world), log_(log) {}

bool BumpDetector::overlaps(const glm::vec3& c, float r, float h, const PhysicalObject& o) {
  const glm::vec3 lo = *o.bboxMin.ptr(), hi = *o.bboxMax.ptr();
  const glm::vec3 base = *o.position.ptr();
  if (base.y + hi.y < c.y || base.y + lo.y > c.y + h) return false;  // above or below the body
  // The circle's centre in the object's frame; then the distance to the footprint rectangle.
  const glm::vec3 local = glm::inverse(*o.orientation.ptr()) * (c - base);
  const float dx = std::max({lo.x - local.x, 0.0f, local.x - hi.x});
  const float dz = std::max({lo.z - local.z, 0.0f, local.z - hi.z});
  return dx * dx + dz * dz < r * r;
}

void BumpDetector::advanceFrame(const FrameContext&) {
  const glm::vec3 feet = *actor_.body().position.ptr();
  std::vector<uint32_t> now;
  const uint32_t self = actor_.body().index();
  world_.within(feet, kBodyRadius + 0.05f, [&](PhysicalObject& o) {
    if (o.index() == self) return;
    bool hit = false;
    if (*o.person.ptr()) {
      const glm::vec3 d = *o.position.ptr() - feet;
      hit = d.x * d.x + d.z * d.z < 4 * kBodyRadius * kBodyRadius;
    } else if (*o.avoid.ptr()) {
      hit = overlaps(feet, kBodyRadius, kBodyHeight, o);
    }
    if (hit) now.push_back(o.index());
  });
  std::sort(now.begin(), now.end());
  for (uint32_t i : now)
    if (!std::binary_search(touching_.begin(), touching_.end(), i))
      log_.add(Event{EventType::Bump, EventReason::None, static_cast<int32_t>(self), static_cast<int32_t>(i), NAN});
  touching_ = std::move(now);
}

}  // namespace gp
