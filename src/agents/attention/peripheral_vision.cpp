#include "agents/attention/peripheral_vision.h"

#include <algorithm>

#include "agents/attention/attention_manager.h"
#include "world/vision/periphery.h"
#include "world/vision/time_to_contact.h"

namespace gp {

PeripheralVision::PeripheralVision(Actor& actor, World& world, Config cfg)
    : Agent(cfg.name + "." + actor.id()),
      actor_(actor),
      gazeSrc_(actor),
      world_(world),
      cfg_(std::move(cfg)),
      channel_(RequestChannel::of(actor.bundle().child("requests"))),
      radius_(actor.attention().get<double>("perception_radius")),
      immediateTtc_(actor.attention().get<double>("immediate_ttc")),
      monitorProbability_(actor.attention().get<double>("peripheral_monitor_probability")) {}

bool PeripheralVision::relevant(const PhysicalObject& o) const {
  switch (cfg_.relevance) {
    case Config::Any: return true;
    case Config::Feature: return actor_.seenFeature(o, cfg_.feature).value_or(0.0) > 0;
    case Config::Flag:
      if (cfg_.flag == "person") return *o.person.ptr();
      if (cfg_.flag == "moving") return *o.moving.ptr();
      if (cfg_.flag == "avoid") return *o.avoid.ptr();
      if (cfg_.flag == "occluding") return *o.occluding.ptr();
      return false;
  }
  return false;
}

namespace {
// TTC of a relevant object with no positive time to contact (moving away, parallel, or still while
// the actor is still). Such an object is noticed (aware) but not monitored: a monitor request exists
// to re-check a possible collision, and without one each walker in a crowd kept re-looking at every
// other walker in view for as long as it stayed in front.
constexpr float kNoContact = 1e30f;
}  // namespace

void PeripheralVision::advanceFrame(const FrameContext&) {
  RandomStream rng = random("capture");
  const glm::vec3 eye = gazeSrc_.eye();
  const glm::vec3 dir = gazeSrc_.gazeDir();
  const uint32_t self = actor_.body().index();
  scratch_.clear();
  world_.inConeIndices(eye, dir, vision::kPeripheryHalfAngleDeg, static_cast<float>(*radius_.ptr()), [&](uint32_t i) {
    if (i != self && vision::inPeripheralVision(eye, dir, world_.perceivedCentre(i))) scratch_.push_back(i);
  });
  std::sort(scratch_.begin(), scratch_.end());
  // Judge the objects that entered the periphery this frame, lowest TTC first.
  struct Entered {
    uint32_t index;
    float ttc;  // s; a large value when there is no positive TTC
  };
  std::vector<Entered> entered;
  const glm::vec3 bodyPos = *actor_.body().position.ptr();
  const glm::vec3 bodyVel = *actor_.body().velocity.ptr();
  for (uint32_t i : scratch_) {
    if (std::binary_search(inView_.begin(), inView_.end(), static_cast<int32_t>(i))) continue;
    const PhysicalObject& o = world_.object(i);
    float ttc = kNoContact;
    if (relevant(o)) {
      const auto t = vision::timeToContact(bodyPos, bodyVel, *o.position.ptr(), *o.velocity.ptr());
      if (t.seconds && *t.seconds > 0) ttc = *t.seconds;
    } else if (!cfg_.awareOfAll) {
      continue;
    }
    entered.push_back(Entered{i, relevant(o) ? ttc : -1.0f});
  }
  std::stable_sort(entered.begin(), entered.end(), [](const Entered& a, const Entered& b) {
    const float ka = a.ttc < 0 ? 2e30f : a.ttc, kb = b.ttc < 0 ? 2e30f : b.ttc;
    return ka < kb;
  });
  uint32_t n = 0;
  for (const Entered& e : entered) {
    AttentionRequest r;
    r.target = AttentionRequest::Object;
    r.object = static_cast<int32_t>(e.index);
    r.requester = key();
    r.id = n++;
    r.hasMinDistance = true;
    r.minDistance = 0;  // no interest once it has passed behind
    if (e.ttc >= 0 && e.ttc < *immediateTtc_.ptr()) {
      r.kind = AttentionRequest::Immediate;
      r.glance = 1;
    } else if (e.ttc >= 0 && e.ttc < kNoContact && rng.chance(*monitorProbability_.ptr())) {
      r.kind = AttentionRequest::Monitor;
      r.interval = cfg_.monitorInterval;
    } else {
      r.kind = AttentionRequest::Aware;
    }
    channel_.in.set(r);
    if (r.kind != AttentionRequest::Aware) {
      AttentionRequest a = r;
      a.kind = AttentionRequest::Aware;
      channel_.in.set(a);
    }
  }
  inView_.assign(scratch_.begin(), scratch_.end());
}

}  // namespace gp
