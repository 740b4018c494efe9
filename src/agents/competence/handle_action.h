#pragma once
// HandleAction (thesis 5.4.2): moves the objects a competence holds with the end effectors holding
// them. Runs in Phase::Hands, after the mannequin has published this frame's hands. While the
// running competence's status (competence_agent.h) marks a contact's object as held, the object is
// rigidly attached to the effector as they both were in the frame the hold began:
//     q = q_ee * q_ee0^-1 * q_obj0,    p = p_ee + R(q_ee * q_ee0^-1) * (p_obj0 - p_ee0)
// (the thesis's printed forms translate only and multiply in the wrong order: tipping the hand
// must tip the can). The object's position and orientation comms are held (comm.h) and written
// every frame; when the hold ends they are released and the object stays where it was left. A key
// at a frame (the animator dragging the object in the GUI) takes the object back from that frame:
// HandleAction notices it lost the comm and does not take it again in this invocation.
// The effector's point is the palm centre (hands) or the foot's sole point, as body comms give it.
#include <array>

#include "agents/agent.h"
#include "agents/competence/competence_agent.h"
#include "agents/scene/actor.h"
#include "world/world.h"

namespace gp {

class HandleAction final : public Agent {
 public:
  HandleAction(Actor& actor, World& world, Comm<CompetenceStatus>& status);
  Phase phase() const override { return Phase::Hands; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override;
  void loadState(StateReader& r) override;

  // The attach state of one contact (snapshot; laid out without implicit padding).
  struct Hold {
    glm::quat eeRot0{1, 0, 0, 0}, objRot0{1, 0, 0, 0};
    glm::vec3 eePos0{0.0f}, objPos0{0.0f};
    int32_t object = -1;
    uint8_t holding = 0, lost = 0;
    std::array<uint8_t, 2> pad_{};
  };
  static_assert(sizeof(Hold) == 64, "no implicit padding");

 private:
  bool effector(uint8_t e, glm::vec3& p, glm::quat& q) const;
  Actor& actor_;
  World& world_;
  Comm<CompetenceStatus>& status_;
  std::array<Hold, kMaxHandledContacts> holds_{};
  int32_t invocation_ = -1;
};

}  // namespace gp
