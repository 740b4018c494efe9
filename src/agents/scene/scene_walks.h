#pragma once
// SceneWalks: sends an actor's "walk to" commands (ActorDesc.walks, which the viewer's "Walk to it"
// menu item stores) to its navigation agent as WalkRequests, each in the frame nearest its time.
// An object target is walked to where it is in that frame, stopping short of it by its footprint
// radius plus the body's radius and a hand's breadth, on the line from the actor, so that the actor
// ends beside the object instead of bumping into it. Runs in Phase::Perception, before the
// navigation agent (Phase::Behaviour) reads the request in the same frame.
#include <vector>

#include "agents/agent.h"
#include "agents/navigation/walk_request.h"
#include "agents/scene/actor.h"
#include "world/world.h"

namespace gp {

class SceneWalks final : public Agent {
 public:
  // Throws gp::Error naming the actor and walks[i] when a walk names an object that is not in the
  // world or the actor has no navigation agent (no walk.request comm) to send it to.
  SceneWalks(Actor& actor, World& world, const std::vector<WalkToDesc>& walks);
  Phase phase() const override { return Phase::Perception; }
  void advanceFrame(const FrameContext& ctx) override;

  static constexpr float kClearance = 0.1f;  // m, left between the body and the object it walks to

 private:
  struct Timed {
    int frame;
    const PhysicalObject* object;  // null: `position`
    glm::vec3 position;
    float yawDeg;
    int32_t face;
  };
  Actor& actor_;
  Comm<WalkRequest>* request_;
  std::vector<Timed> walks_;  // no private state changes with frames
};

// Adds SceneWalks for the actor when it has walk commands (after its navigation agent).
void addSceneWalks(Timeline& t, Actor& actor, World& world, const ActorDesc& desc);

}  // namespace gp
