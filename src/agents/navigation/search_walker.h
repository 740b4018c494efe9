#pragma once
// SearchWalker: the walking side of an attention search (4.4.3): when the attention manager gives
// up scanning and picks a search destination in the semicircle ahead (actors.<id>.search.destination,
// counted by search.destinations), the actor walks there (a WalkRequest to its navigation agent),
// and the search goes on from wherever the walk takes it. Runs in Phase::Perception, so it sees
// the destination the attention manager chose in the previous frame.
#include "agents/agent.h"
#include "agents/navigation/walk_request.h"
#include "agents/scene/actor.h"

namespace gp {

class Timeline;

class SearchWalker final : public Agent {
 public:
  // The comms must exist (attention manager and navigation agent): see addSearchWalker.
  SearchWalker(Actor& actor, const Comm<glm::vec3>& destination, const Comm<int>& count, Comm<WalkRequest>& request);
  Phase phase() const override { return Phase::Perception; }
  void reset() override { sent_ = 0; }
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override { w.pod(sent_); }
  void loadState(StateReader& r) override { r.pod(sent_); }

 private:
  const Comm<glm::vec3>& destination_;
  const Comm<int>& count_;
  Comm<WalkRequest>& request_;
  int32_t sent_ = 0;  // destinations walked to so far (state)
};

// Adds a SearchWalker when the actor has both an attention manager and a navigation agent.
void addSearchWalker(Timeline& t, Actor& actor);

}  // namespace gp
