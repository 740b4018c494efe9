#include "agents/scene/overlays.h"

#include <algorithm>

#include "agents/competence/competence_agent.h"
#include "agents/navigation/navigation_agent.h"
#include "agents/scene/simulation.h"
#include "comms/comm_bundle.h"
#include "world/vision/periphery.h"

namespace gp {

namespace {

template <class T>
const T* value(const CommBundle* b, const char* name) {
  if (!b) return nullptr;
  const CommBase* c = b->find(name);
  if (!c || c->type() != typeid(T)) return nullptr;
  const auto* t = static_cast<const Comm<T>*>(c);
  return t->hasValue() ? t->ptr() : nullptr;
}

void addUnique(std::vector<int32_t>& v, int32_t x) {
  if (x >= 0 && std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

}  // namespace

std::vector<ActorOverlays> overlaysAt(const Simulation& sim) {
  std::vector<ActorOverlays> out;
  for (const auto& a : sim.actors()) {
    ActorOverlays o;
    o.actor = a->id();
    const CommBundle* gaze = a->bundle().findChild("gaze");
    const CommBundle* body = a->bundle().findChild("body");
    const glm::vec3* eyes = value<glm::vec3>(body, "eyes");
    const glm::vec3* fix = value<glm::vec3>(gaze, "fixation");
    if (eyes && fix) o.gaze = true, o.eyes = *eyes, o.focus = *fix;
    if (const int* f = value<int>(gaze, "focus_object")) o.focusObject = *f;
    if (const auto* aw = value<std::vector<int32_t>>(gaze, "aware")) o.aware = *aw;
    const glm::vec3* dir = value<glm::vec3>(body, "gaze_dir");
    const double* radius = value<double>(&a->attention(), "perception_radius");
    if (eyes && dir && radius) {
      o.periphery = true;
      o.gazeDir = *dir;
      o.peripheryHalfAngleDeg = vision::kPeripheryHalfAngleDeg;
      o.perceptionRadius = static_cast<float>(*radius);
    }
    if (const auto* nav = dynamic_cast<const NavigationAgent*>(sim.timeline().findAgent("navigation." + a->id()))) {
      const WalkGenerator& w = nav->walker();
      if (w.walking() && !w.path().empty()) {
        const KochanekBartelsSpline& s = w.path();
        const int n = std::max(1, static_cast<int>(s.maxParameter() * kPathSamplesPerSegment));
        for (int i = 0; i <= n; ++i) {
          const glm::vec2 p = s.point(s.maxParameter() * static_cast<float>(i) / static_cast<float>(n));
          o.path.emplace_back(p.x, 0.0f, p.y);
        }
        const glm::vec2 f = w.plannedFootfall().p;
        o.footfalls.emplace_back(f.x, 0.0f, f.y);
      }
    }
    const CommBundle* walk = a->bundle().findChild("walk");
    if (const int* v = value<int>(walk, "stopped_for")) addUnique(o.collisions, *v);
    if (const int* v = value<int>(walk, "speeding_for")) addUnique(o.collisions, *v);
    const auto self = static_cast<int32_t>(a->body().index());
    for (const Event& e : sim.events().events())
      if (e.actor == self && (e.type == EventType::CollisionPredicted || e.type == EventType::ImminentInPath)) addUnique(o.collisions, e.object);
    if (const auto* comp = dynamic_cast<const CompetenceAgent*>(sim.timeline().findAgent("competence." + a->id())))
      o.contacts = comp->contactPositions();
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace gp
