#include "agents/competence/competence_agent.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "agents/attention/attention_manager.h"
#include "agents/attention/peripheral_vision.h"
#include "agents/body/motion_library.h"
#include "agents/competence/handle_action.h"
#include "agents/navigation/obstacle_avoidance.h"
#include "agents/navigation/walk_request.h"
#include "agents/scene/simulation.h"
#include "agents/timeline.h"
#include "comms/error.h"
#include "world/vision/collision_detector.h"
#include "world/vision/occlusion_test.h"

namespace gp {

namespace {

constexpr double kFadeIn = 0.2;    // s, the action layer's fade in from what was playing
constexpr double kFadeOut = 0.3;   // s, and out at the motion's end
constexpr double kFaceForwardDeg = 2.0;  // deg, the head counts as facing forward within this
constexpr float kFallAccel = 9.81f;  // m/s^2, gravity, for the predicted catch point of a reacted-to object
constexpr float kCollisionCourse = 1.0f;  // m, closest approach that confirms a collision course
constexpr float kMinFixation = 0.2f;      // s, a fixation shorter than this is not judged (as the navigation agent)
constexpr float kMaxFixation = 0.5f;      // s, a longer look is judged in fixations of this length

struct CacheEntry {
  std::weak_ptr<const PreparedCompetence> ptr;
  std::string stamp;
};
std::mutex cacheMutex;
std::map<std::string, CacheEntry> cache;

template <class T>
const Comm<T>* findComm(const CommBundle* b, std::string_view name) {
  if (!b) return nullptr;
  CommBase* c = b->find(name);
  return c && c->type() == typeid(T) ? static_cast<const Comm<T>*>(c) : nullptr;
}

float yawOf(const glm::quat& q) {
  const glm::vec3 f = q * glm::vec3(0, 0, 1);
  return static_cast<float>(glm::degrees(std::atan2(f.x, f.z)));
}

}  // namespace

std::shared_ptr<const PreparedCompetence> loadPreparedCompetence(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto time = std::filesystem::last_write_time(path, ec);
  const std::string stamp = std::to_string(size) + ":" + std::to_string(time.time_since_epoch().count());
  {
    std::lock_guard<std::mutex> lock(cacheMutex);
    auto it = cache.find(path);
    if (it != cache.end() && it->second.stamp == stamp)
      if (auto p = it->second.ptr.lock()) return p;
  }
  auto p = std::make_shared<PreparedCompetence>();
  p->path = path;
  p->competence = loadCompetence(path);
  try {
    p->clip = loadMotionShared(resolveCompetenceMotion(path, p->competence.motion), p->competence.rig);
  } catch (const Error& e) {
    throw Error(path + ": motion: " + e.what());
  }
  if (p->clip->empty()) throw Error(path + ": motion: no frames");
  const double len = p->clip->duration() + 1e-6;
  for (size_t i = 0; i < p->competence.periods.size(); ++i)
    if (p->competence.periods[i].start > len)
      throw Error(path + ": periods[" + std::to_string(i) + "].start: after the motion's end (" + std::to_string(p->clip->duration()) + " s)");
  for (size_t i = 0; i < p->competence.contacts.size(); ++i)
    for (size_t k = 0; k < p->competence.contacts[i].points.size(); ++k)
      if (p->competence.contacts[i].points[k].time > len)
        throw Error(path + ": contacts[" + std::to_string(i) + "].points[" + std::to_string(k) + "].time: after the motion's end");
  p->adapter = std::make_shared<const MotionAdapter>(p->clip, p->competence);
  std::lock_guard<std::mutex> lock(cacheMutex);
  cache[path] = CacheEntry{p, stamp};
  return p;
}

const char* competencePhaseName(int32_t phase) {
  switch (phase) {
    case CompetenceStatus::Waiting: return "waiting";
    case CompetenceStatus::Searching: return "searching";
    case CompetenceStatus::Reacting: return "reacting";
    case CompetenceStatus::Walking: return "walking";
    case CompetenceStatus::Running: return "running";
    default: return "idle";
  }
}

CheckedInvocation checkInvocation(const SceneDescription& scene, const CompetenceInvocationDesc& d, const std::string& where) {
  CheckedInvocation out;
  try {
    out.prep = loadPreparedCompetence(resolveAssetPath(scene, d.file));
  } catch (const Error& e) {
    throw Error(where + ".file: " + e.what());
  }
  const Competence& c = out.prep->competence;
  out.params = UserParams(c, d, where, d.file);
  for (const auto& [name, arg] : d.contacts)
    if (c.contactIndex(name) < 0) throw Error(where + ".contacts." + name + ": the competence " + d.file + " has no contact of that name");
  return out;
}

CompetenceAgent::CompetenceAgent(Actor& actor, World& world, EventLog& log, const SceneDescription& scene, const ActorDesc& desc)
    : Agent("competence." + actor.id()),
      actor_(actor),
      world_(world),
      log_(log),
      channel_(RequestChannel::of(actor.bundle().child("requests"))),
      layer_(actor.bundle().child("motion").addContinuous<PoseLayer>("action", PoseLayer{}, {"the competence's adapted motion (pose_layer.h)"})),
      status_(actor.bundle().child("competence").addContinuous<CompetenceStatus>("status", CompetenceStatus{}, {"what the running competence is doing"})),
      keepHeadStill_(actor.attention().get<bool>("keep_head_still")),
      keepShouldersStill_(actor.attention().get<bool>("keep_shoulders_still")) {
  const double fps = world.timeline().fps();
  // Errors name the invocation by its JSON path in the scene file.
  size_t actorIndex = 0;
  while (actorIndex < scene.actors.size() && &scene.actors[actorIndex] != &desc && scene.actors[actorIndex].id != desc.id) ++actorIndex;
  for (size_t i = 0; i < desc.competences.size(); ++i) {
    const CompetenceInvocationDesc& d = desc.competences[i];
    const std::string where = "actors[" + std::to_string(actorIndex) + "].competences[" + std::to_string(i) + "]";
    Invocation inv;
    CheckedInvocation checked = checkInvocation(scene, d, where);
    inv.prep = std::move(checked.prep);
    inv.params = std::move(checked.params);
    inv.frame = secondsToFrame(d.time, fps);
    const Competence& c = inv.prep->competence;
    inv.args.resize(c.contacts.size());
    for (const auto& [name, arg] : d.contacts) {
      const int k = c.contactIndex(name);
      assert(k >= 0 && "checkInvocation checked the contact names");
      Arg& a = inv.args[static_cast<size_t>(k)];
      if (auto* id = std::get_if<std::string>(&arg)) {
        const PhysicalObject* o = world.find(*id);
        if (!o) throw Error(where + ".contacts." + name + ": no object or actor '" + *id + "'");
        a.kind = Arg::Object;
        a.object = static_cast<int32_t>(o->index());
      } else if (auto* p = std::get_if<glm::vec3>(&arg)) {
        a.kind = Arg::Position;
        a.position = *p;
      } else if (std::holds_alternative<ContactSearch>(arg)) {
        a.kind = Arg::Search;
      } else {
        a.kind = Arg::React;
      }
    }
    invocations_.push_back(std::move(inv));
  }
  std::stable_sort(invocations_.begin(), invocations_.end(), [](const Invocation& a, const Invocation& b) { return a.frame < b.frame; });
}

void CompetenceAgent::reset() {
  st_ = State{};
  rng_ = random("eye_action");
  gaze_ = actor_.bundle().findChild("gaze");
}

void CompetenceAgent::event(EventType t, int32_t object) {
  Event e;
  e.type = t;
  e.actor = static_cast<int32_t>(actor_.body().index());
  e.object = object;
  log_.add(e);
}

glm::vec3 CompetenceAgent::toMotion(const glm::vec3& w) const { return glm::conjugate(st_.placeRot) * (w - st_.placePos); }
glm::vec3 CompetenceAgent::toWorld(const glm::vec3& m) const { return st_.placeRot * m + st_.placePos; }

glm::vec3 CompetenceAgent::contactWorld(size_t i) const {
  const ContactState& c = st_.contacts[i];
  if (c.object >= 0 && !c.fixedPoint) return *world_.object(static_cast<uint32_t>(c.object)).position.ptr();
  return c.world;
}

std::vector<glm::vec3> CompetenceAgent::contactPositions() const {
  std::vector<glm::vec3> out;
  if (st_.phase != CompetenceStatus::Running && st_.phase != CompetenceStatus::Walking) return out;
  for (size_t i = 0; i < st_.contacts.size(); ++i)
    if (st_.contacts[i].resolved) out.push_back(contactWorld(i));
  return out;
}

void CompetenceAgent::setHeadStill(bool still, int frame) {
  if (!still && !st_.headHeld) return;
  keepHeadStill_.hold(index());
  st_.headHeld = 1;
  keepHeadStill_.set(still ? true : keepHeadStill_.keyedAt(frame).value_or(false));
}

void CompetenceAgent::publishStatus(double t) {
  CompetenceStatus s;
  s.phase = st_.phase;
  s.invocation = st_.current < static_cast<int32_t>(invocations_.size()) ? st_.current : -1;
  s.period = st_.period;
  s.time = t;
  s.object.fill(-1);
  if (s.invocation >= 0 && st_.phase == CompetenceStatus::Running) {
    const Competence& c = invocations_[static_cast<size_t>(st_.current)].prep->competence;
    for (size_t i = 0; i < c.contacts.size() && i < kMaxHandledContacts; ++i) {
      s.object[i] = st_.contacts[i].object;
      s.effector[i] = static_cast<uint8_t>(c.contacts[i].handleEffector());
      if (st_.contacts[i].object >= 0 && st_.contacts[i].holding) s.holdMask |= 1u << i;
    }
  }
  status_.set(s);
}

void CompetenceAgent::advanceFrame(const FrameContext& ctx) {
  double t = 0;
  while (st_.current < static_cast<int32_t>(invocations_.size())) {
    const Invocation& inv = invocations_[static_cast<size_t>(st_.current)];
    if (st_.phase == CompetenceStatus::Idle) {
      if (ctx.frame < inv.frame) break;
      st_.phase = CompetenceStatus::Waiting;
      st_.contacts.assign(inv.prep->competence.contacts.size(), ContactState{});
      st_.searchSent = st_.walkSent = 0;
      st_.fix = Fixation{};
      st_.course = st_.watched = -1;
    }
    if (st_.phase != CompetenceStatus::Running) {
      if (!resolve(ctx)) break;
      begin(ctx);
    }
    t = (ctx.frame - st_.startFrame) / ctx.fps;
    if (t > inv.prep->adapter->length() + 1e-9) {
      finish(ctx);
      continue;  // the next invocation may start in this frame
    }
    run(ctx);
    break;
  }
  if (st_.phase != CompetenceStatus::Running) {
    PoseLayer off;
    off.pose = layer_.ptr()->pose;
    off.weight = 0;
    layer_.set(off);
  }
  publishStatus(t);
}

bool CompetenceAgent::resolve(const FrameContext& ctx) {
  const Invocation& inv = invocations_[static_cast<size_t>(st_.current)];
  const Competence& c = inv.prep->competence;
  const glm::quat rot = glm::normalize(*actor_.body().orientation.ptr());
  const glm::vec3 pos = *actor_.body().position.ptr();
  bool all = true;
  for (size_t i = 0; i < c.contacts.size(); ++i) {
    ContactState& cs = st_.contacts[i];
    if (cs.resolved) continue;
    const Arg& a = inv.args[i];
    switch (a.kind) {
      case Arg::Original:
        // The original place, relative to where the actor stands now.
        cs.world = rot * c.contacts[i].position + pos;
        cs.resolved = 1;
        break;
      case Arg::Position:
        cs.world = a.position;
        cs.resolved = 1;
        break;
      case Arg::Object:
        cs.object = a.object;
        cs.resolved = 1;
        break;
      case Arg::Search: {
        st_.phase = CompetenceStatus::Searching;
        const std::string& feature = c.contacts[i].name;
        auto suitable = [&](int32_t o) {
          if (o < 0 || static_cast<size_t>(o) >= world_.size() || o == static_cast<int32_t>(actor_.body().index())) return false;
          const auto v = actor_.seenFeature(world_.object(static_cast<uint32_t>(o)), feature);
          return v && *v >= 1.0;
        };
        // The attention search found one: it is looking at it for the search.
        const Comm<int>* kind = findComm<int>(gaze_, "focus_kind");
        const Comm<int>* focus = findComm<int>(gaze_, "focus_object");
        const Comm<int>* source = findComm<int>(gaze_, "look_source");
        if (st_.searchSent && kind && focus && source && kind->hasValue() && *kind->ptr() == 1 &&
            *source->ptr() == static_cast<int>(LookSource::Search) && suitable(*focus->ptr())) {
          cs.object = *focus->ptr();
          cs.resolved = 1;
        }
        // Already aware of a suitable object it can see (the aware list also holds objects in the
        // periphery behind occluders): use it, the first in the aware list.
        if (!cs.resolved)
          if (const auto* aware = findComm<std::vector<int32_t>>(gaze_, "aware"); aware && aware->hasValue())
            for (int32_t o : *aware->ptr())
              if (suitable(o) && !occluded(o)) {
                cs.object = o;
                cs.resolved = 1;
                break;
              }
        if (cs.resolved) {
          if (st_.searchSent) {
            AttentionRequest r;
            r.kind = AttentionRequest::StopSearch;
            r.requester = key();
            channel_.in.set(r);
            st_.searchSent = 0;
          }
          break;
        }
        if (!st_.searchSent) {
          AttentionRequest r;
          r.kind = AttentionRequest::Search;
          r.requester = key();
          r.id = static_cast<uint32_t>(i);
          r.setFeature(feature.size() > 31 ? feature.substr(0, 31) : feature);
          channel_.in.set(r);
          st_.searchSent = 1;
        }
        all = false;
        break;
      }
      case Arg::React:
        if (!resolveReact(i, ctx)) {
          st_.phase = CompetenceStatus::Reacting;
          all = false;
        }
        break;
    }
  }
  if (!all) return false;
  // Walking to a far target (5.6): where the actor stood relative to the first far contact with
  // contact points, keeping its heading.
  if (!st_.walkSent) {
    const CommBundle* walk = actor_.bundle().findChild("walk");
    auto* request = walk ? walk->find("request") : nullptr;
    for (size_t i = 0; i < c.contacts.size(); ++i) {
      if (c.contacts[i].secondary() || inv.args[i].kind == Arg::React) continue;
      const glm::vec3 now = contactWorld(i);
      const glm::vec3 wanted = rot * c.contacts[i].position + pos;
      const glm::vec2 off(now.x - wanted.x, now.z - wanted.z);
      if (glm::length(off) <= kReach) continue;
      if (!request || request->type() != typeid(WalkRequest)) break;  // no navigation agent: start in place
      // Facing the contact as in the motion: the heading is the direction from where the actor is
      // now to the contact (so it walks up to it rather than past it), the stand point where the
      // contact is at its original place relative to that heading.
      const glm::vec2 toward(now.x - pos.x, now.z - pos.z);
      const float yaw = glm::length(toward) > 1e-3f ? std::atan2(toward.x, toward.y) : glm::radians(yawOf(rot));
      const glm::quat face = glm::angleAxis(yaw, glm::vec3(0, 1, 0));
      WalkRequest w;
      const glm::vec3 stand = now - face * glm::vec3(c.contacts[i].position.x, 0, c.contacts[i].position.z);
      w.position = glm::vec3(stand.x, 0, stand.z);
      w.yawDeg = glm::degrees(yaw);
      w.faceAtEnd = 1;
      w.requester = static_cast<int32_t>(st_.current);
      static_cast<Comm<WalkRequest>*>(request)->set(w);
      st_.walkSent = 1;
      st_.phase = CompetenceStatus::Walking;
      return false;
    }
    st_.walkSent = 2;  // nothing to walk to
  }
  if (st_.walkSent == 1) {
    const Comm<bool>* arrived = findComm<bool>(actor_.bundle().findChild("walk"), "arrived");
    if (!arrived || !arrived->hasValue() || !*arrived->ptr()) return false;
    st_.walkSent = 2;
  }
  return true;
}

bool CompetenceAgent::occluded(int32_t object) const {
  // The occlusion test of 3.4.4 from the eyes, against the occluders near the line of sight.
  const PhysicalObject& t = world_.object(static_cast<uint32_t>(object));
  const glm::vec3 eye = eyePosition(actor_);
  auto box = [](const PhysicalObject& o) {
    return vision::OrientedBox{*o.position.ptr(), glm::normalize(*o.orientation.ptr()), glm::max(o.halfExtents(), glm::vec3(1e-3f))};
  };
  const glm::vec3 c = t.centre();
  const float reach = 0.5f * glm::length(glm::vec2(c.x - eye.x, c.z - eye.z)) + t.footprintRadius();
  std::vector<vision::OrientedBox> occ;
  world_.within(0.5f * (eye + c), reach, [&](const PhysicalObject& o) {
    if (&o != &t && &o != &actor_.body() && *o.occluding.ptr()) occ.push_back(box(o));
  });
  if (occ.empty()) return false;
  try {
    return vision::testOcclusion(eye, vision::occlusionTargetFromBox(box(t), eye), occ).occluded;
  } catch (const Error&) {
    return false;  // the eye inside the target's footprint: nothing can be between
  }
}

bool CompetenceAgent::resolveReact(size_t i, const FrameContext& ctx) {
  const Invocation& inv = invocations_[static_cast<size_t>(st_.current)];
  const Competence& c = inv.prep->competence;
  const ContactArg& arg = c.contacts[i];
  const auto* aware = findComm<std::vector<int32_t>>(gaze_, "aware");
  if (!aware || !aware->hasValue()) return false;
  // The collision detector of 3.5.1 as the navigation agent runs it, led by attention: the object
  // the actor fixates has its bearing taken at the fixation's start and now; a constant bearing
  // (vision::judgeCollision), confirmed by the straight-line closest approach passing within
  // kCollisionCourse, puts it on a collision course. A long look is judged in fixations of
  // kMaxFixation.
  const float now = static_cast<float>(ctx.time);
  const glm::vec3 eye = eyePosition(actor_);
  const float heading = static_cast<float>(actor_.yawDeg());
  const glm::vec3 me = *actor_.body().position.ptr();
  const glm::vec3 myVel = *actor_.body().velocity.ptr();
  const Comm<int>* kind = findComm<int>(gaze_, "focus_kind");
  const Comm<int>* focusObj = findComm<int>(gaze_, "focus_object");
  const int32_t focus = kind && focusObj && kind->hasValue() && focusObj->hasValue() && *kind->ptr() == 1 ? *focusObj->ptr() : -1;
  auto fixate = [&](int32_t o) {
    Fixation& f = st_.fix;
    f.object = o;
    f.start = now;
    f.eye = eye;
    f.heading = heading;
    f.velocity = myVel;
    if (o >= 0) {
      const PhysicalObject& obj = world_.object(static_cast<uint32_t>(o));
      f.objPosition = *obj.position.ptr();
      f.objVelocity = *obj.velocity.ptr();
    }
  };
  // Watching (5.6.2): the first object with the contact's feature the actor sees coming towards
  // it is looked at (an immediate request), so that the collision detector can time a fixation on it.
  if (st_.watched < 0)
    for (int32_t o : *aware->ptr()) {
      if (o < 0 || static_cast<size_t>(o) >= world_.size() || o == static_cast<int32_t>(actor_.body().index())) continue;
      const PhysicalObject& obj = world_.object(static_cast<uint32_t>(o));
      const auto v = actor_.seenFeature(obj, arg.name);
      const glm::vec3 rel = *obj.position.ptr() - me, relVel = *obj.velocity.ptr() - myVel;
      if (!v || *v < 1.0 || glm::length(glm::vec2(relVel.x, relVel.z)) < 0.1f || glm::dot(glm::vec2(rel.x, rel.z), glm::vec2(relVel.x, relVel.z)) >= 0) continue;
      AttentionRequest r;
      r.kind = AttentionRequest::Immediate;
      r.target = AttentionRequest::Object;
      r.object = o;
      r.requester = key();
      r.id = static_cast<uint32_t>((st_.current << 16) | 62);
      r.moveEyes = 1;
      channel_.in.set(r);
      st_.watched = o;
      break;
    }
  if (focus < 0 || static_cast<size_t>(focus) >= world_.size() || focus == static_cast<int32_t>(actor_.body().index())) {
    st_.fix.object = -1;
  } else if (st_.fix.object != focus) {
    fixate(focus);
  } else if (st_.course != focus && now - st_.fix.start >= kMinFixation) {
    const PhysicalObject& obj = world_.object(static_cast<uint32_t>(focus));
    const auto v = actor_.seenFeature(obj, arg.name);
    if (v && *v >= 1.0) {
      const vision::CollisionJudgement j = vision::judgeCollision(
          vision::ViewerState{st_.fix.eye, st_.fix.heading, st_.fix.velocity}, vision::ViewerState{eye, heading, myVel},
          vision::PointState{st_.fix.objPosition, st_.fix.objVelocity}, vision::PointState{*obj.position.ptr(), *obj.velocity.ptr()});
      const glm::vec3 rel = *obj.position.ptr() - me, relVel = *obj.velocity.ptr() - myVel;
      const float ttc = j.ttc.seconds.value_or(-1.0f);
      if (j.collision() && (ttc > 0 || j.verdict == vision::CollisionVerdict::InContact) &&
          closestApproach(glm::vec2(rel.x, rel.z), glm::vec2(relVel.x, relVel.z)).distance <= kCollisionCourse)
        st_.course = focus;
    }
    if (now - st_.fix.start >= kMaxFixation) fixate(focus);
  }
  if (st_.course < 0) return false;
  // The object on a collision course, while the actor is aware of it and it still approaches.
  const int32_t o = st_.course;
  if (std::find(aware->ptr()->begin(), aware->ptr()->end(), o) == aware->ptr()->end()) return false;
  // The motion's time from its start to the contact point, and the contact's distance from the
  // actor in the original motion (on the ground plane).
  const double tContact = arg.points.empty() ? 0.0 : arg.points.front().time;
  const float dOrig = glm::length(glm::vec2(arg.position.x, arg.position.z));
  const float dt = static_cast<float>(1.0 / world_.timeline().fps());
  const PhysicalObject& obj = world_.object(static_cast<uint32_t>(o));
  const glm::vec3 p = *obj.position.ptr();
  const glm::vec3 vel = *obj.velocity.ptr();
  const glm::vec2 rel(p.x - me.x, p.z - me.z), vh(vel.x, vel.z);
  const float speed = glm::length(vh);
  if (speed < 0.1f || glm::dot(rel, vh) >= 0) {  // no longer approaching
    st_.course = -1;
    return false;
  }
  const glm::vec2 dir = vh / speed;
  const float along = -glm::dot(rel, dir);
  const float miss = glm::length(rel + dir * along);
  // The interception point: in the direction of approach at the original contact's distance.
  const float toIntercept = along - std::sqrt(std::max(0.0f, dOrig * dOrig - miss * miss));
  const double ttc = toIntercept / speed;
  if (ttc > tContact + 0.5 * dt) return false;  // not yet
  // Where it will be when the hands get there (ballistic, drag neglected over this short time).
  const float tau = static_cast<float>(std::max(0.0, tContact));
  ContactState& cs = st_.contacts[i];
  cs.object = o;
  cs.world = p + vel * tau + glm::vec3(0, -0.5f * kFallAccel * tau * tau, 0);
  if (cs.world.y < 0) cs.world.y = 0;
  cs.fixedPoint = 1;
  cs.resolved = 1;
  st_.course = -1;
  st_.fix.object = -1;
  // Turn to face the approach: the motion was made facing +z towards its contact.
  const glm::vec2 toward = -dir;
  st_.placeRot = glm::angleAxis(std::atan2(toward.x, toward.y), glm::vec3(0, 1, 0));
  st_.faceForward = 1;  // marks that placeRot was chosen here (begin keeps it)
  return true;
}

void CompetenceAgent::begin(const FrameContext& ctx) {
  const bool keepRot = st_.faceForward == 1;
  st_.faceForward = 0;
  st_.phase = CompetenceStatus::Running;
  st_.startFrame = ctx.frame;
  st_.period = -1;
  st_.placePos = *actor_.body().position.ptr();
  if (!keepRot) st_.placeRot = glm::normalize(*actor_.body().orientation.ptr());
  // A contact given no argument is at its original place relative to where the actor stands to
  // run the motion - after any walk, not where it stood when invoked.
  const Invocation& inv = invocations_[static_cast<size_t>(st_.current)];
  for (size_t i = 0; i < st_.contacts.size() && i < inv.args.size(); ++i)
    if (inv.args[i].kind == Arg::Original) st_.contacts[i].world = toWorld(inv.prep->competence.contacts[i].position);
  if (actor_.state.followsKeys() || actor_.state.heldBy(index())) {
    actor_.state.hold(index());
    actor_.state.set("acting");
    st_.stateHeld = 1;
  }
  event(EventType::CompetenceStart, -1);
}

void CompetenceAgent::periodStart(int k, const FrameContext& ctx) {
  const Invocation& inv = invocations_[static_cast<size_t>(st_.current)];
  const Competence& c = inv.prep->competence;
  // EyeAction: immediate looks, the first success wins.
  auto request = [&](AttentionRequest::Kind kind, size_t i) {
    AttentionRequest r;
    r.kind = kind;
    r.requester = key();
    r.id = static_cast<uint32_t>((st_.current << 16) | (k << 6) | static_cast<int>(i));
    const ContactState& cs = st_.contacts[i];
    if (cs.object >= 0) {
      r.target = AttentionRequest::Object;
      r.object = cs.object;
    } else {
      r.target = AttentionRequest::Location;
      r.point = contactWorld(i);
    }
    const std::string& n = c.contacts[i].name;
    r.glance = static_cast<int8_t>(inv.params.value(k, "glance", n));
    r.moveEyes = static_cast<int8_t>(inv.params.value(k, "move_eyes", n));
    r.hasMinDistance = true;
    r.minDistance = inv.params.value(k, "min_distance", n);
    r.interval = inv.params.value(k, "monitor_interval", n);
    return r;
  };
  for (size_t i = 0; i < c.contacts.size(); ++i)
    if (rng_.chance(inv.params.value(k, "look", c.contacts[i].name))) {
      channel_.in.set(request(AttentionRequest::Immediate, i));
      break;
    }
  for (size_t i = 0; i < c.contacts.size(); ++i) {
    ContactState& cs = st_.contacts[i];
    const std::string& n = c.contacts[i].name;
    if (!cs.monitoring) {
      if (rng_.chance(inv.params.value(k, "monitor_start", n))) {
        channel_.in.set(request(AttentionRequest::Monitor, i));
        cs.monitoring = 1;
      }
    } else if (rng_.chance(inv.params.value(k, "monitor_stop", n))) {
      channel_.in.set(request(AttentionRequest::Purge, i));
      cs.monitoring = 0;
    }
  }
  st_.headStill = inv.params.value(k, "head_still") >= 0.5 ? 1 : 0;
  st_.faceForward = inv.params.value(k, "face_forward") >= 0.5 ? 1 : 0;
  if (st_.faceForward) {
    AttentionRequest r;
    r.kind = AttentionRequest::Immediate;
    r.target = AttentionRequest::Local;
    r.point = glm::vec3(0, 0, 1);
    r.requester = key();
    r.id = static_cast<uint32_t>((st_.current << 16) | (k << 6) | 63);
    r.moveEyes = 1;
    channel_.in.set(r);
  }
  // HandleAction: which objects are held in this period. A held object's contact is frozen where
  // it was taken from, so the hand carrying it does not chase it.
  for (size_t i = 0; i < c.contacts.size(); ++i) {
    ContactState& cs = st_.contacts[i];
    const bool hold = cs.object >= 0 && inv.params.value(k, "hold", c.contacts[i].name) >= 0.5;
    if (hold && !cs.holding) cs.frozen = toMotion(contactWorld(i));
    cs.holding = hold ? 1 : 0;
  }
  (void)ctx;
}

void CompetenceAgent::run(const FrameContext& ctx) {
  const Invocation& inv = invocations_[static_cast<size_t>(st_.current)];
  const Competence& c = inv.prep->competence;
  const MotionAdapter& ad = *inv.prep->adapter;
  const double t = (ctx.frame - st_.startFrame) / ctx.fps;
  const int k = c.periodAt(t);
  if (k != st_.period) {
    // Every period started since the last frame, in order (a short period is not skipped).
    for (int j = st_.period + 1; j <= k; ++j) periodStart(j, ctx);
    st_.period = k;
  }
  // Contact events: a contact point's time passed in this frame.
  const double prev = t - 1.0 / ctx.fps;
  for (size_t i = 0; i < c.contacts.size(); ++i)
    for (const ContactPoint& q : c.contacts[i].points)
      if (q.time <= t && (q.time > prev || (st_.startFrame == ctx.frame && q.time <= t))) {
        event(EventType::CompetenceContact, st_.contacts[i].object);
        break;
      }
  // Head still: from the period start, or once the head faces forward.
  bool still = st_.headStill != 0;
  if (st_.faceForward) {
    const Comm<double>* hy = findComm<double>(gaze_, "head_yaw");
    const Comm<double>* hp = findComm<double>(gaze_, "head_pitch");
    const bool forward = hy && hp && hy->hasValue() && hp->hasValue() && std::fabs(*hy->ptr()) < kFaceForwardDeg &&
                         std::fabs(*hp->ptr()) < kFaceForwardDeg;
    still = forward;
  }
  setHeadStill(still, ctx.frame);
  // The motion owns the torso: the attention manager's torso twist, applied after the action
  // layer, would carry a hand at full reach off its contact. The shoulders stay as they were.
  keepShouldersStill_.hold(index());
  keepShouldersStill_.set(true);
  st_.shouldersHeld = 1;
  // The adapted motion.
  newPositions_.resize(c.contacts.size());
  for (size_t i = 0; i < c.contacts.size(); ++i)
    newPositions_[i] = st_.contacts[i].holding ? st_.contacts[i].frozen : toMotion(contactWorld(i));
  ad.adapt(t, newPositions_, pose_, joints_);
  PoseLayer l;
  const RigidTransform root{st_.placeRot, st_.placePos + glm::vec3(0, ad.hipHeight(), 0)};
  l.pose = BodyPose::fromPose(pose_, root);
  const double len = ad.length();
  // No fade in at the scene's first frame (as a clip played from time 0 starts fully).
  double w = st_.startFrame == 0 ? 1.0 : std::min(1.0, (t + 1.0 / ctx.fps) / kFadeIn);
  if (len - t < kFadeOut) w = std::min(w, std::max(0.0, (len - t) / kFadeOut));
  l.weight = static_cast<float>(std::clamp(w, 0.0, 1.0));
  layer_.set(l);
}

void CompetenceAgent::finish(const FrameContext& ctx) {
  // Purge this competence's monitor requests, give back the head and the state.
  AttentionRequest r;
  r.kind = AttentionRequest::Purge;
  r.target = AttentionRequest::NoTarget;
  r.requester = key();
  channel_.in.set(r);
  if (st_.headHeld) {
    keepHeadStill_.hold(index());
    keepHeadStill_.set(keepHeadStill_.keyedAt(ctx.frame).value_or(false));
    keepHeadStill_.release();
    st_.headHeld = 0;
  }
  if (st_.shouldersHeld) {
    keepShouldersStill_.hold(index());
    keepShouldersStill_.set(keepShouldersStill_.keyedAt(ctx.frame).value_or(false));
    keepShouldersStill_.release();
    st_.shouldersHeld = 0;
  }
  if (st_.stateHeld && actor_.state.heldBy(index())) {
    actor_.state.set(actor_.state.keyedAt(ctx.frame).value_or("standing"));
    actor_.state.release();
  }
  st_.stateHeld = 0;
  event(EventType::CompetenceEnd, -1);
  st_.current += 1;
  st_.phase = CompetenceStatus::Idle;
  st_.period = -1;
  st_.contacts.clear();
}

void CompetenceAgent::saveState(StateWriter& w) const {
  w.pod(st_.current);
  w.pod(st_.phase);
  w.pod(st_.startFrame);
  w.pod(st_.period);
  w.pod(st_.searchSent);
  w.pod(st_.walkSent);
  w.pod(st_.headStill);
  w.pod(st_.faceForward);
  w.pod(st_.headHeld);
  w.pod(st_.stateHeld);
  w.pod(st_.shouldersHeld);
  w.pod(st_.placePos);
  w.pod(st_.placeRot);
  w.pod(st_.fix);
  w.pod(st_.course);
  w.pod(st_.watched);
  w.pod(static_cast<uint32_t>(st_.contacts.size()));
  for (const ContactState& c : st_.contacts) {
    w.pod(c.object);
    w.pod(c.world);
    w.pod(c.frozen);
    w.pod(c.resolved);
    w.pod(c.monitoring);
    w.pod(c.holding);
    w.pod(c.fixedPoint);
  }
}

void CompetenceAgent::loadState(StateReader& r) {
  r.pod(st_.current);
  r.pod(st_.phase);
  r.pod(st_.startFrame);
  r.pod(st_.period);
  r.pod(st_.searchSent);
  r.pod(st_.walkSent);
  r.pod(st_.headStill);
  r.pod(st_.faceForward);
  r.pod(st_.headHeld);
  r.pod(st_.stateHeld);
  r.pod(st_.shouldersHeld);
  r.pod(st_.placePos);
  r.pod(st_.placeRot);
  r.pod(st_.fix);
  r.pod(st_.course);
  r.pod(st_.watched);
  st_.contacts.resize(r.pod<uint32_t>());
  for (ContactState& c : st_.contacts) {
    r.pod(c.object);
    r.pod(c.world);
    r.pod(c.frozen);
    r.pod(c.resolved);
    r.pod(c.monitoring);
    r.pod(c.holding);
    r.pod(c.fixedPoint);
  }
}

void addCompetenceAgents(Timeline& t, Actor& a, World& w, EventLog& log, const SceneDescription& scene, const ActorDesc& d) {
  if (d.competences.empty()) return;
  // A peripheral vision agent per contact the actor reacts with (5.6.2), watching for its feature.
  std::vector<std::string> features;
  for (const auto& inv : d.competences)
    for (const auto& [name, arg] : inv.contacts)
      if (std::holds_alternative<ContactReact>(arg) && std::find(features.begin(), features.end(), name) == features.end())
        features.push_back(name);
  for (const std::string& f : features) {
    PeripheralVision::Config cfg;
    cfg.name = "competence_" + f;
    cfg.relevance = PeripheralVision::Config::Feature;
    cfg.feature = f;
    cfg.awareOfAll = false;
    t.add<PeripheralVision>(a, w, cfg);
  }
  CompetenceAgent& agent = t.add<CompetenceAgent>(a, w, log, scene, d);
  t.add<HandleAction>(a, w, agent.status());
}

nlohmann::json competenceRecord(const Actor& a, const SceneDescription& scene) {
  const CommBundle* b = a.bundle().findChild("competence");
  const Comm<CompetenceStatus>* s = findComm<CompetenceStatus>(b, "status");
  if (!s || !s->hasValue()) return nullptr;
  const CompetenceStatus& st = *s->ptr();
  if (st.phase == CompetenceStatus::Idle || st.invocation < 0) return nullptr;
  const ActorDesc* d = nullptr;
  for (const ActorDesc& x : scene.actors)
    if (x.id == a.id()) d = &x;
  if (!d) return nullptr;
  // The invocations sorted by time, as the agent runs them.
  std::vector<size_t> order(d->competences.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return secondsToFrame(d->competences[x].time, scene.fps) < secondsToFrame(d->competences[y].time, scene.fps); });
  if (static_cast<size_t>(st.invocation) >= order.size()) return nullptr;
  const CompetenceInvocationDesc& inv = d->competences[order[static_cast<size_t>(st.invocation)]];
  nlohmann::json j;
  j["file"] = inv.file;
  j["phase"] = competencePhaseName(st.phase);
  if (st.phase == CompetenceStatus::Running) {
    j["time"] = std::round(st.time * 1e6) / 1e6;
    try {
      auto prep = loadPreparedCompetence(resolveAssetPath(scene, inv.file));
      if (st.period >= 0 && static_cast<size_t>(st.period) < prep->competence.periods.size())
        j["period"] = prep->competence.periods[static_cast<size_t>(st.period)].name;
      nlohmann::json held = nlohmann::json::array();
      for (size_t i = 0; i < prep->competence.contacts.size() && i < kMaxHandledContacts; ++i)
        if (st.holdMask & (1u << i)) held.push_back(prep->competence.contacts[i].name);
      if (!held.empty()) j["holding"] = held;
    } catch (const Error&) {
    }
  }
  return j;
}

}  // namespace gp
