#pragma once
// BumpDetector: reports a `bump` event when an actor's body volume (a vertical cylinder of
// kBodyRadius around the pelvis, ground to kBodyHeight) overlaps an avoid object's oriented box or
// another actor's body, once per contact episode (again only after the contact has ended).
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
  void reset() override { touching_.clear(); }
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override { saveValue(w, touching_); }
  void loadState(StateReader& r) override { loadValue(r, touching_); }

  // True when a vertical cylinder (ground centre c, radius r, height h) overlaps the object's box.
  static bool overlaps(const glm::vec3& c, float r, float h, const PhysicalObject& o);

 private:
  Actor& actor_;
  World& world_;
  EventLog& log_;
  std::vector<uint32_t> touching_;  // objects in contact last frame (sorted)
};

}  // namespace gp
