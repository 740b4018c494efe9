#include "agents/scene/scene_walks.h"

#include <cmath>

#include "agents/scene/simulation.h"
#include "agents/timeline.h"
#include "comms/comm_bundle.h"
#include "comms/error.h"

namespace gp {

SceneWalks::SceneWalks(Actor& actor, World& world, const std::vector<WalkToDesc>& walks)
    : Agent("scene_walks." + actor.id()), actor_(actor) {
  CommBundle* w = actor.bundle().findChild("walk");
  CommBase* c = w ? w->find("request") : nullptr;
  if (!c || c->type() != typeid(WalkRequest))
    throw Error("actor '" + actor.id() + "': walks: the actor has no navigation agent to walk with");
  request_ = static_cast<Comm<WalkRequest>*>(c);
  const double fps = world.timeline().fps();
  for (size_t i = 0; i < walks.size(); ++i) {
    const WalkToDesc& d = walks[i];
    Timed t{secondsToFrame(d.time, fps), nullptr, d.position, static_cast<float>(d.face_yaw.value_or(0.0)), d.face_yaw ? 1 : 0};
    if (!d.object.empty()) {
      t.object = world.find(d.object);
      if (!t.object)
        throw Error("actor '" + actor.id() + "': walks[" + std::to_string(i) + "].object: no object or actor has the id '" + d.object + "'");
    }
    walks_.push_back(t);
  }
}

void SceneWalks::advanceFrame(const FrameContext& ctx) {
  for (const Timed& t : walks_) {
    if (t.frame != ctx.frame) continue;
    WalkRequest r;
    r.position = t.position;
    if (t.object) {
      const glm::vec3 at = t.object->centre(), from = *actor_.body().position.ptr();
      glm::vec2 d(at.x - from.x, at.z - from.z);
      const float len = glm::length(d);
      const float stop = t.object->footprintRadius() + kBodyRadius + kClearance;
      // Already beside it (or on it): stay where it is rather than walk through it.
      r.position = len > stop ? glm::vec3(at.x - d.x / len * stop, 0.0f, at.z - d.y / len * stop) : glm::vec3(from.x, 0.0f, from.z);
    }
    r.position.y = 0.0f;
    r.yawDeg = t.yawDeg;
    r.faceAtEnd = t.face;
    if (r.finite()) request_->set(r);
  }
}

void addSceneWalks(Timeline& t, Actor& actor, World& world, const ActorDesc& desc) {
  if (!desc.walks.empty()) t.add<SceneWalks>(actor, world, desc.walks);
}

}  // namespace gp
