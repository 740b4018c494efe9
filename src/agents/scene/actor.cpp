#include "agents/scene/actor.h"

#include <cmath>

#include "world/scene_params.h"

namespace gp {

namespace {
// One comm per parameter table entry, with the scene's value or the table's default.
void addParams(CommBundle& b, std::span<const ParamSpec> table, const nlohmann::json& given) {
  for (const ParamSpec& p : table) {
    const std::string doc = std::string(p.doc) + (p.unit[0] ? std::string(" [") + p.unit + "]" : "");
    const nlohmann::json* v = given.contains(p.name) ? &given.at(p.name) : nullptr;
    switch (p.kind) {
      case ParamKind::Number:
        b.addKeyed<double>(p.name, v ? v->get<double>() : p.def, {doc, p.min, p.max});
        break;
      case ParamKind::Integer:
        b.addKeyed<int>(p.name, v ? v->get<int>() : static_cast<int>(p.def), {doc, p.min, p.max});
        break;
      case ParamKind::Flag:
        b.addKeyed<bool>(p.name, v ? v->get<bool>() : p.def != 0, {doc});
        break;
      case ParamKind::Direction: {
        glm::vec3 d(static_cast<float>(p.defDir[0]), static_cast<float>(p.defDir[1]), static_cast<float>(p.defDir[2]));
        if (v) d = glm::vec3((*v)[0].get<float>(), (*v)[1].get<float>(), (*v)[2].get<float>());
        b.addKeyed<glm::vec3>(p.name, d, {doc, p.min, p.max});
        break;
      }
    }
  }
}
}  // namespace

Actor::Actor(CommBundle& bundle, PhysicalObject& body, const ActorDesc& d)
    : state(bundle.addKeyed<std::string>("state", std::string("standing"), {"what the actor is doing"})),
      bundle_(bundle),
      body_(body),
      attention_(bundle.child("attention")),
      walking_(bundle.child("walking")),
      substitutes_(d.substitute_features),
      own_(d.features) {
  addParams(attention_, kAttentionParams, d.attention);
  addParams(walking_, kWalkingParams, d.walking);
  CommBundle& f = bundle.child("features");
  for (const auto& [name, value] : own_) f.addKeyed<double>(name, value, {"the actor's reaction value [0,1]", 0, 1});
}

std::optional<double> Actor::ownFeature(const std::string& name) const {
  if (CommBundle* f = bundle_.findChild("features"))
    if (CommBase* c = f->find(name); c && c->hasValue()) return *static_cast<Comm<double>*>(c)->ptr();
  return std::nullopt;
}

std::optional<double> Actor::substituteFeature(const std::string& objectId, const std::string& name) const {
  auto o = substitutes_.find(objectId);
  if (o == substitutes_.end()) return std::nullopt;
  auto f = o->second.find(name);
  if (f == o->second.end()) return std::nullopt;
  return f->second;
}

std::optional<double> Actor::seenFeature(const PhysicalObject& o, const std::string& name) const {
  if (auto s = substituteFeature(o.id(), name)) return s;
  return o.feature(name);
}

double Actor::reactionProbability(const PhysicalObject& o, const std::vector<std::string>& features) const {
  double sum = 0;
  int n = 0;
  for (const auto& f : features) {
    const auto seen = seenFeature(o, f);
    const auto own = ownFeature(f);
    if (!seen || !own) continue;
    sum += *seen * *own;
    ++n;
  }
  return n ? sum / n : 0.0;
}

glm::vec3 Actor::root() const { return *body_.position.ptr() + glm::vec3(0, kPelvisHeight, 0); }

float Actor::yawDeg() const {
  const glm::vec3 fwd = *body_.orientation.ptr() * glm::vec3(0, 0, 1);
  return glm::degrees(std::atan2(fwd.x, fwd.z));
}

}  // namespace gp
