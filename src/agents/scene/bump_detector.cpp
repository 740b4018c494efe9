#include "agents/scene/bump_detector.h"

#include <algorithm>

namespace gp {
namespace {

template <class T>
const Comm<T>* findComm(const CommBundle* b, std::string_view name) {
  if (!b) return nullptr;
  const CommBase* c = b->find(name);
  return c && c->type() == typeid(T) ? static_cast<const Comm<T>*>(c) : nullptr;
}

}  // namespace

BumpDetector::BumpDetector(Actor& actor, World& world, EventLog& log)
    : Agent("bump." + actor.id()), actor_(actor), world_(world), log_(log) {}

void BumpDetector::reset() {
  touching_.clear();
  steppingOver_ = findComm<int>(actor_.bundle().findChild("walk"), "stepping_over");
  const CommBundle* body = actor_.bundle().findChild("body");
  feet_[0] = findComm<glm::vec3>(body, "left_foot");
  feet_[1] = findComm<glm::vec3>(body, "right_foot");
}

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

bool BumpDetector::contains(const glm::vec3& p, float margin, const PhysicalObject& o) {
  const glm::vec3 lo = *o.bboxMin.ptr() - glm::vec3(margin), hi = *o.bboxMax.ptr() + glm::vec3(margin);
  const glm::vec3 local = glm::inverse(*o.orientation.ptr()) * (p - *o.position.ptr());
  return local.x > lo.x && local.x < hi.x && local.y > lo.y && local.y < hi.y && local.z > lo.z && local.z < hi.z;
}

void BumpDetector::advanceFrame(const FrameContext&) {
  const glm::vec3 feet = *actor_.body().position.ptr();
  std::vector<uint32_t> now;
  const uint32_t self = actor_.body().index();
  // The object being stepped over, if any and if the feet are known.
  int32_t over = steppingOver_ && steppingOver_->hasValue() ? *steppingOver_->ptr() : -1;
  const bool feetKnown = feet_[0] && feet_[1] && feet_[0]->hasValue() && feet_[1]->hasValue();
  if (over < 0 || static_cast<size_t>(over) >= world_.size() || !feetKnown) over = -1;
  // Each body cylinder's radius is its actor's walking.body_radius (the mesh Simulation built).
  auto radiusOf = [](const PhysicalObject& o) { return std::max(1e-3f, (*o.bboxMax.ptr()).x); };
  const float radius = radiusOf(actor_.body());
  world_.within(feet, radius + 0.05f, [&](PhysicalObject& o) {
    if (o.index() == self || static_cast<int32_t>(o.index()) == over) return;
    bool hit = false;
    if (*o.person.ptr()) {
      const glm::vec3 d = *o.position.ptr() - feet;
      const float reach = radius + radiusOf(o);
      hit = d.x * d.x + d.z * d.z < reach * reach;
    } else if (*o.avoid.ptr()) {
      hit = overlaps(feet, radius, kBodyHeight, o);
    }
    if (hit) now.push_back(o.index());
  });
  if (over >= 0) {
    const PhysicalObject& o = world_.object(static_cast<uint32_t>(over));
    if (*o.avoid.ptr() && (contains(*feet_[0]->ptr(), kFootMargin, o) || contains(*feet_[1]->ptr(), kFootMargin, o)))
      now.push_back(o.index());
  }
  std::sort(now.begin(), now.end());
  for (uint32_t i : now)
    if (!std::binary_search(touching_.begin(), touching_.end(), i))
      log_.add(Event{EventType::Bump, EventReason::None, static_cast<int32_t>(self), static_cast<int32_t>(i), NAN});
  touching_ = std::move(now);
}

}  // namespace gp
