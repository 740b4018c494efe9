#include "agents/scene/simulation.h"

#include <cmath>
#include <map>

#include "agents/attention/attention_manager.h"
#include "agents/body/mannequin_agent.h"
#include "agents/competence/competence_agent.h"
#include "agents/navigation/navigation_agent.h"
#include "agents/navigation/search_walker.h"
#include "agents/scene/bump_detector.h"
#include "agents/scene/scene_walks.h"
#include "world/mesh.h"

namespace gp {

int secondsToFrame(double seconds, double fps) { return static_cast<int>(std::lround(seconds * fps)); }

namespace {

glm::quat yawQuat(double deg) { return glm::angleAxis(static_cast<float>(glm::radians(deg)), glm::vec3(0, 1, 0)); }

MeshPtr buildShapeMesh(const SceneDescription& s, const ObjectDesc& o);

// Objects of the same shape share one mesh (a street of identical posts builds one post).
MeshPtr shapeMesh(const SceneDescription& s, const ObjectDesc& o, std::map<std::string, MeshPtr>& cache) {
  const std::string key = std::to_string(o.shape.kind) + "|" + std::to_string(o.shape.box.x) + "," +
                          std::to_string(o.shape.box.y) + "," + std::to_string(o.shape.box.z) + "|" +
                          std::to_string(o.shape.radius) + "|" + std::to_string(o.shape.height) + "|" + o.shape.mesh;
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  MeshPtr m = buildShapeMesh(s, o);
  cache.emplace(key, m);
  return m;
}

MeshPtr buildShapeMesh(const SceneDescription& s, const ObjectDesc& o) {
  switch (o.shape.kind) {
    case ShapeDesc::Box: return makeBox(o.shape.box);
    case ShapeDesc::Cylinder: return makeCylinder(static_cast<float>(o.shape.radius), static_cast<float>(o.shape.height));
    case ShapeDesc::Sphere: return makeSphere(static_cast<float>(o.shape.radius));
    case ShapeDesc::Mesh: {
      const std::string path = resolveAssetPath(s, o.shape.mesh);
      try {
        return loadMesh(path);
      } catch (const Error& e) {
        throw Error("object '" + o.id + "': " + e.what());
      }
    }
  }
  throw Error("object '" + o.id + "': unknown shape");
}

ObjectFlags flagsOf(const std::vector<std::string>& names) {
  ObjectFlags f;
  for (const auto& n : names) {
    if (n == "person") f.person = true;
    else if (n == "moving") f.moving = true;
    else if (n == "avoid") f.avoid = true;
    else if (n == "occluding") f.occluding = true;
  }
  return f;
}

}  // namespace

Simulation::Simulation(const SceneDescription& scene, const SimulationOptions& opts) : scene_(scene) {
  TimelineConfig cfg;
  cfg.fps = scene.fps;
  cfg.length = scene.frames;
  cfg.seed = opts.seed.value_or(scene.seed);
  cfg.cacheBudgetBytes = opts.cacheBudgetBytes;
  timeline_ = std::make_unique<Timeline>(cfg);
  world_ = std::make_unique<World>(*timeline_);
  events_ = std::make_unique<EventLog>(timeline_->root());
  const int last = scene.frames - 1;

  std::map<std::string, MeshPtr> meshes;
  for (const ObjectDesc& o : scene.objects) {
    PhysicalObject& obj = world_->addObject(o.id, shapeMesh(scene, o, meshes), flagsOf(o.flags), o.colour);
    obj.position.setKey(0, o.ballistic ? o.ballistic->from : o.position);
    obj.orientation.setKey(0, yawQuat(o.yaw));
    for (const auto& [name, value] : o.features) obj.setFeature(name, value);
    if (o.velocity) {
      // Constant velocity: two linear keys, so the keys' rate is the velocity at every frame.
      obj.position.setKey(last, o.position + *o.velocity * static_cast<float>(last / scene.fps));
    }
    for (const ObjectKeyDesc& k : o.keys) {
      const int f = std::min(last, secondsToFrame(k.time, scene.fps));
      if (k.position) obj.position.setKey(f, *k.position);
      if (k.yaw) obj.orientation.setKey(f, yawQuat(*k.yaw));
    }
    if (o.ballistic) {
      const BallisticDesc& b = *o.ballistic;
      world_->addBallistic(obj, Launch{b.launch_time, b.from, b.speed, b.elevation, b.azimuth, b.drag});
    }
  }
  CommBundle& actorsBundle = timeline_->root().child("actors");
  // The body cylinder has the actor's own walking.body_radius, so other actors see its footprint.
  std::map<double, MeshPtr> bodyMeshes;
  for (const ActorDesc& a : scene.actors) {
    const double radius = a.walking.contains("body_radius") ? a.walking.at("body_radius").get<double>() : kBodyRadius;
    MeshPtr& bodyMesh = bodyMeshes[radius];
    if (!bodyMesh) bodyMesh = makeCylinder(static_cast<float>(radius), kBodyHeight, 12);
    PhysicalObject& body = world_->addObject(a.id, bodyMesh,
                                             ObjectFlags{.person = true, .moving = true, .avoid = true, .occluding = false},
                                             glm::vec3(0.85f, 0.75f, 0.6f));
    body.position.setKey(0, a.position);
    body.orientation.setKey(0, yawQuat(a.yaw));
    actors_.push_back(std::make_unique<Actor>(actorsBundle.child(a.id), body, a));
  }
  world_->addAgents();
  // Each actor's agents, in pipeline order (phases order them within a frame; this order only
  // breaks ties inside a phase). Behaviour families add their agents here, one call each.
  for (size_t i = 0; i < actors_.size(); ++i) {
    Actor& a = *actors_[i];
    const ActorDesc& d = scene.actors[i];
    (void)d;
    // [attention] perception + attention agents for `a`
    addAttentionAgents(*timeline_, a, *world_, *events_, d);
    // [navigation] the walk generator and the reactive walking agents for `a` (before the mannequin)
    addNavigationAgent(*timeline_, a, *world_, *events_, scene, d);
    // [walks] the scene's "walk to" commands, sent to the navigation agent at their times
    addSceneWalks(*timeline_, a, *world_, d);
    // [search] an attention search's destinations, walked to (4.4.3)
    addSearchWalker(*timeline_, a);
    // [mannequin] the mannequin agent for `a`
    addMannequinAgent(*timeline_, a, scene, d);
    // [competence] the actor's competence invocations (issue 7)
    addCompetenceAgents(*timeline_, a, *world_, *events_, scene, d);
    timeline_->add<BumpDetector>(a, *world_, *events_);
  }
  for (const std::string& s : opts.sets) applySet(s, 0);
}

Simulation::~Simulation() {
  actors_.clear();
  events_.reset();
  world_.reset();
  timeline_.reset();
}

Actor* Simulation::findActor(std::string_view id) const {
  for (const auto& a : actors_)
    if (a->id() == id) return a.get();
  return nullptr;
}

void Simulation::applySet(const std::string& assignment, int frame) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw Error("--set '" + assignment + "': expected PATH=VALUE");
  timeline_->root().setFromText(assignment.substr(0, eq), assignment.substr(eq + 1), frame);
}

namespace {
nlohmann::json vec(const glm::vec3& v) {
  auto r = [](float x) { return std::round(static_cast<double>(x) * 1e6) / 1e6; };
  return nlohmann::json::array({r(v.x), r(v.y), r(v.z)});
}
nlohmann::json quat(const glm::quat& q) {
  auto r = [](float x) { return std::round(static_cast<double>(x) * 1e6) / 1e6; };
  return nlohmann::json::array({r(q.x), r(q.y), r(q.z), r(q.w)});
}
template <class T>
const T* commValue(const CommBundle* b, std::string_view name) {
  if (!b) return nullptr;
  CommBase* c = b->find(name);
  if (!c || !c->hasValue() || c->type() != typeid(T)) return nullptr;
  return static_cast<Comm<T>*>(c)->ptr();
}
double deg(double v) { return std::round(v * 1e4) / 1e4; }

// The fields the attention manager and the mannequin publish (docs/dump-format.md); absent while
// the agents that publish them are not there.
void addGazeAndBody(nlohmann::json& j, const Actor& a, const World& w) {
  using nlohmann::json;
  const CommBundle* gaze = a.bundle().findChild("gaze");
  const CommBundle* body = a.bundle().findChild("body");
  if (const int* kind = commValue<int>(gaze, "focus_kind")) {
    const int* obj = commValue<int>(gaze, "focus_object");
    const glm::vec3* pt = commValue<glm::vec3>(gaze, "focus_point");
    if (*kind == 1 && obj && *obj >= 0 && static_cast<size_t>(*obj) < w.size()) j["focus"] = json{{"object", w.object(static_cast<uint32_t>(*obj)).id()}};
    else if (*kind == 2 && pt) j["focus"] = json{{"location", vec(*pt)}};
    else if (*kind == 3 && pt) j["focus"] = json{{"local", vec(*pt)}};
    else j["focus"] = nullptr;
  }
  if (auto* f = commValue<glm::vec3>(gaze, "fixation")) j["fixation"] = vec(*f);
  if (auto* g = commValue<glm::vec3>(body, "gaze_dir")) j["gaze_dir"] = vec(*g);
  const double* hy = commValue<double>(gaze, "head_yaw");
  const double* hp = commValue<double>(gaze, "head_pitch");
  if (hy && hp) j["head"] = json{{"yaw", deg(*hy)}, {"pitch", deg(*hp)}};
  if (auto* sy = commValue<double>(gaze, "shoulder_yaw")) j["shoulders"] = json{{"yaw", deg(*sy)}};
  if (auto* look = commValue<int>(gaze, "look"); look && *look > 0) j["look"] = *look == 1 ? "glance" : "gaze";
  static const char* sources[] = {nullptr, "immediate", "monitor", "search", "undirected_forward", "undirected_object", "undirected_random"};
  if (auto* src = commValue<int>(gaze, "look_source"); src && *src > 0 && *src < 7) j["look_source"] = sources[*src];
  if (auto* aware = commValue<std::vector<int32_t>>(gaze, "aware")) {
    json ids = json::array();
    for (int32_t i : *aware)
      if (i >= 0 && static_cast<size_t>(i) < w.size()) ids.push_back(w.object(static_cast<uint32_t>(i)).id());
    j["aware"] = ids;
  }
  json eff = json::object(), ori = json::object();
  for (const char* n : {"head", "left_hand", "right_hand", "left_foot", "right_foot"})
    if (auto* p = commValue<glm::vec3>(body, n)) eff[n] = vec(*p);
  for (const char* n : {"head", "left_hand", "right_hand"})
    if (auto* q = commValue<glm::quat>(body, std::string(n) + "_orientation")) ori[n] = quat(*q);
  if (!eff.empty()) j["effectors"] = eff;
  if (auto* pelvis = commValue<glm::vec3>(body, "pelvis")) j["root"] = vec(*pelvis);  // the posed pelvis
  if (!ori.empty()) j["effector_orientations"] = ori;
  if (auto* planted = commValue<std::string>(body, "planted"); planted && !planted->empty()) j["planted"] = *planted;
}

// The navigation agent's comms (actors.<id>.walk, docs/dump-format.md "walk"); absent without it.
void addWalk(nlohmann::json& j, const Actor& a, const World& w) {
  using nlohmann::json;
  const CommBundle* b = a.bundle().findChild("walk");
  const bool* walking = commValue<bool>(b, "walking");
  if (!walking) return;
  json k;
  k["walking"] = *walking;
  if (auto* v = commValue<bool>(b, "arrived")) k["arrived"] = *v;
  if (auto* v = commValue<int>(b, "planted")) k["planted"] = *v == 0 ? "left" : "right";
  if (auto* v = commValue<glm::vec3>(b, "destination")) k["destination"] = vec(*v);
  for (const char* name : {"stopped_for", "speeding_for"})  // absent when it does not apply
    if (const int* v = commValue<int>(b, name); v && *v >= 0 && static_cast<size_t>(*v) < w.size())
      k[name] = w.object(static_cast<uint32_t>(*v)).id();
  j["walk"] = k;
}

}  // namespace

nlohmann::json Simulation::frameRecord() const {
  using nlohmann::json;
  const int f = timeline_->frame();
  json rec;
  rec["frame"] = f;
  rec["time"] = std::round(timeline_->timeOf(f) * 1e6) / 1e6;
  json actors = json::object();
  for (const auto& a : actors_) {
    json j;
    j["root"] = vec(a->root());
    j["yaw"] = std::round(static_cast<double>(a->yawDeg()) * 1e4) / 1e4;
    j["speed"] = std::round(static_cast<double>(glm::length(*a->body().velocity.ptr())) * 1e6) / 1e6;
    j["state"] = *a->state.ptr();
    addGazeAndBody(j, *a, *world_);
    if (json c = competenceRecord(*a, scene_); !c.is_null()) j["competence"] = c;
    addWalk(j, *a, *world_);
    actors[a->id()] = j;
  }
  rec["actors"] = actors;
  json objects = json::object();
  for (const PhysicalObject* o : world_->all()) {
    if (*o->person.ptr()) continue;
    objects[o->id()] = json{{"position", vec(*o->position.ptr())}, {"orientation", quat(*o->orientation.ptr())}};
  }
  rec["objects"] = objects;
  json events = json::array();
  for (const Event& e : events_->events()) {
    json j;
    if (e.actor >= 0) j["actor"] = world_->object(static_cast<uint32_t>(e.actor)).id();
    j["type"] = eventTypeName(e.type);
    if (e.object >= 0) j["object"] = world_->object(static_cast<uint32_t>(e.object)).id();
    if (e.reason != EventReason::None) j["reason"] = eventReasonName(e.reason);
    if (e.type == EventType::CollisionPredicted) j["ttc"] = std::isfinite(e.value) ? json(e.value) : json(nullptr);
    events.push_back(j);
  }
  rec["events"] = events;
  return rec;
}

}  // namespace gp
