#include "agents/competence/handle_action.h"

namespace gp {

HandleAction::HandleAction(Actor& actor, World& world, Comm<CompetenceStatus>& status)
    : Agent("handle_action." + actor.id()), actor_(actor), world_(world), status_(status) {}

void HandleAction::reset() {
  holds_.fill(Hold{});
  invocation_ = -1;
}

bool HandleAction::effector(uint8_t e, glm::vec3& p, glm::quat& q) const {
  const CommBundle* b = actor_.bundle().findChild("body");
  if (!b) return false;
  const char* pos = nullptr;
  const char* ori = nullptr;
  switch (static_cast<EndEffector>(e)) {
    case EndEffector::LeftHand: pos = "left_hand", ori = "left_hand_orientation"; break;
    case EndEffector::RightHand: pos = "right_hand", ori = "right_hand_orientation"; break;
    case EndEffector::LeftFoot: pos = "left_foot"; break;
    case EndEffector::RightFoot: pos = "right_foot"; break;
    default: return false;
  }
  CommBase* pc = b->find(pos);
  if (!pc || pc->type() != typeid(glm::vec3) || !pc->hasValue()) return false;
  p = *static_cast<Comm<glm::vec3>*>(pc)->ptr();
  q = glm::quat(1, 0, 0, 0);
  if (ori) {
    CommBase* oc = b->find(ori);
    if (oc && oc->type() == typeid(glm::quat) && oc->hasValue()) q = glm::normalize(*static_cast<Comm<glm::quat>*>(oc)->ptr());
  } else {
    q = glm::normalize(*actor_.body().orientation.ptr());  // feet: the body's heading
  }
  return true;
}

void HandleAction::advanceFrame(const FrameContext&) {
  const CompetenceStatus& s = *status_.ptr();
  if (s.invocation != invocation_) {
    // A new invocation: let go of anything still held and forget who took what back.
    for (Hold& h : holds_) {
      if (h.holding && h.object >= 0) {
        PhysicalObject& o = world_.object(static_cast<uint32_t>(h.object));
        if (o.position.heldBy(index())) o.position.release();
        if (o.orientation.heldBy(index())) o.orientation.release();
      }
      h = Hold{};
    }
    invocation_ = s.invocation;
  }
  for (size_t i = 0; i < kMaxHandledContacts; ++i) {
    Hold& h = holds_[i];
    const bool want = (s.holdMask & (1u << i)) != 0 && s.object[i] >= 0 && static_cast<size_t>(s.object[i]) < world_.size();
    if (h.holding) {
      PhysicalObject& o = world_.object(static_cast<uint32_t>(h.object));
      if (!o.position.heldBy(index())) {
        // A key took it back (the GUI's drag): it stays the animator's for this invocation.
        if (o.orientation.heldBy(index())) o.orientation.release();
        h.holding = 0;
        h.lost = 1;
        continue;
      }
      if (!want || s.object[i] != h.object) {
        o.position.release();
        o.orientation.release();
        h.holding = 0;
        continue;
      }
    }
    if (!want || h.lost) continue;
    glm::vec3 pe;
    glm::quat qe;
    if (!effector(s.effector[i], pe, qe)) continue;
    PhysicalObject& o = world_.object(static_cast<uint32_t>(s.object[i]));
    if (!h.holding) {
      h.object = s.object[i];
      h.eePos0 = pe;
      h.eeRot0 = qe;
      h.objPos0 = *o.position.ptr();
      h.objRot0 = glm::normalize(*o.orientation.ptr());
      h.holding = 1;
      o.position.hold(index());
      o.orientation.hold(index());
    }
    // The rigid attachment: the hand's rotation since the grasp applied to the object's offset.
    const glm::quat d = glm::normalize(qe * glm::conjugate(h.eeRot0));
    o.position.set(pe + d * (h.objPos0 - h.eePos0));
    o.orientation.set(glm::normalize(d * h.objRot0));
  }
}

void HandleAction::saveState(StateWriter& w) const {
  w.pod(invocation_);
  w.pod(holds_);
}

void HandleAction::loadState(StateReader& r) {
  r.pod(invocation_);
  r.pod(holds_);
}

}  // namespace gp
