#pragma once
// BumpDetector: reports a `bump` event when an actor's body volume (a vertical cylinder of the
// actor's walking.body_radius around the pelvis, ground to kBodyHeight) overlaps an avoid object's
// oriented box or another actor's body, once per contact episode (again only after the contact
// has ended).
// The object the actor is stepping over (the navigation agent's `walk.stepping_over`, from the
// planning of the step over to its end) is judged by the feet instead: stepping over it puts the
// body cylinder over the low box by design, so only a foot's lowest sole point (the mannequin's
// `body.left_foot` / `body.right_foot`) inside its box - a foot landing on it or kicking it - is
// a bump. Before and after the step over, and for every other object, the body cylinder decides.
#include <vector>

#include "agents/agent.h"
#include "agents/scene/actor.h"
#include "world/event.h"
#include "world/world.h"

namespace gp {

class BumpDetector final : public Agent {
 public:
  BumpDetector(Actor& actor, World& world, EventLog& log);
  Phase phase() const override { return Phase::Record; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override { saveValue(w, touching_); }
  void loadState(StateReader& r) override { loadValue(r, touching_); }

  // True when a vertical cylinder (ground centre c, radius r, height h) overlaps the object's box.
  static bool overlaps(const glm::vec3& c, float r, float h, const PhysicalObject& o);
  // True when point p is inside the object's box grown by `margin` (m) on every side.
  static bool contains(const glm::vec3& p, float margin, const PhysicalObject& o);

  // How far outside its box a foot's lowest sole point still counts as touching it (m): the
  // sole's lowest point is one point of a foot about 0.25 m long and 0.1 m wide.
  static constexpr float kFootMargin = 0.03f;

 private:
  Actor& actor_;
  World& world_;
  EventLog& log_;
  // Comms of other agents, found once every agent exists (null without a navigation agent or
  // mannequin agent: then no object is judged by the feet).
  const Comm<int>* steppingOver_ = nullptr;
  const Comm<glm::vec3>* feet_[2] = {nullptr, nullptr};
  std::vector<uint32_t> touching_;  // objects in contact last frame (sorted)
};

}  // namespace gp
