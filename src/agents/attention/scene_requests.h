#pragma once
// SceneRequests: sends an actor's scene-file requests (ActorDesc.requests, which the GUI's menus
// also store) to its attention manager, each in the frame nearest its time. Runs in
// Phase::Perception, so a request is attended in the frame it is sent (before the manager runs).
#include <vector>

#include "agents/agent.h"
#include "agents/attention/attention_request.h"
#include "agents/scene/actor.h"
#include "world/world.h"

namespace gp {

class SceneRequests final : public Agent {
 public:
  // Throws gp::Error when a request names an object that is not in the world.
  SceneRequests(Actor& actor, World& world, const std::vector<RequestDesc>& requests);
  Phase phase() const override { return Phase::Perception; }
  void advanceFrame(const FrameContext& ctx) override;

 private:
  struct Timed {
    int frame;
    AttentionRequest request;
  };
  RequestChannel channel_;
  std::vector<Timed> requests_;  // in scene order; no private state changes with frames
  std::vector<RequestDesc> descs_;
};

}  // namespace gp
