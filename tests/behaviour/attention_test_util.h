#pragma once
// Helpers shared by the attention tests: scenes from JSON text, a requester agent that writes
// requests at chosen frames, and readers for the gaze comms.
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "agents/attention/attention_manager.h"
#include "agents/scene/simulation.h"

namespace gp::attention_test {

inline SceneDescription scene(const std::string& json) { return parseSceneText(json, "test.json"); }

// An agent of another family (Phase::Behaviour, so its requests written in frame f reach the
// manager in frame f + 1) that sends `plan[f]` at frame f and records the notices it gets.
class Requester final : public Agent {
 public:
  Requester(std::string name, Actor& a) : Agent(std::move(name)), ch_(RequestChannel::of(a.bundle().child("requests"))) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& ctx) override {
    for (const RequestStatus& s : ch_.noticesFor(key())) notices[ctx.frame].push_back(s);
    auto it = plan.find(ctx.frame);
    if (it == plan.end()) return;
    for (AttentionRequest r : it->second) {
      r.requester = key();
      ch_.in.set(r);
    }
  }
  std::map<int, std::vector<AttentionRequest>> plan;
  std::map<int, std::vector<RequestStatus>> notices;  // frame -> notices seen then (test only)

 private:
  RequestChannel ch_;
};

inline AttentionRequest objectRequest(AttentionRequest::Kind k, const World& w, const std::string& id) {
  AttentionRequest r;
  r.kind = k;
  r.target = AttentionRequest::Object;
  r.object = static_cast<int32_t>(w.find(id)->index());
  return r;
}

template <class T>
const T& gazeValue(const Actor& a, const char* name) {
  return *a.bundle().findChild("gaze")->get<T>(name).ptr();
}

// Events of a type (and reason) in the frame shown.
inline int countEvents(Simulation& sim, EventType t, EventReason r = EventReason::Count) {
  int n = 0;
  for (const Event& e : sim.events().events())
    if (e.type == t && (r == EventReason::Count || e.reason == r)) ++n;
  return n;
}

// Pitch (deg) and body-relative yaw of the line from the eyes to the fixation point.
inline double gazePitch(const Actor& a) {
  const glm::vec3 d = gazeValue<glm::vec3>(a, "fixation") - eyePosition(a);
  return glm::degrees(std::atan2(static_cast<double>(d.y), std::hypot(static_cast<double>(d.x), static_cast<double>(d.z))));
}

// Yaw (deg, from the body's forward towards its left) of the line from the eyes to the fixation.
inline double gazeYaw(const Actor& a) {
  const glm::vec3 d = gazeValue<glm::vec3>(a, "fixation") - eyePosition(a);
  double y = glm::degrees(std::atan2(static_cast<double>(d.x), static_cast<double>(d.z))) - a.yawDeg();
  while (y > 180) y -= 360;
  while (y <= -180) y += 360;
  return y;
}

// Calls fn at every frame where a new look starts (look_count went up), frames [from, to).
inline void forEachLookStart(Simulation& sim, const Actor& a, int from, int to, const std::function<void(int)>& fn) {
  int last = -1;
  if (from > 0) {
    sim.timeline().goTo(from - 1);
    last = gazeValue<int>(a, "look_count");
  } else {
    last = 0;  // no look before frame 0
  }
  for (int f = from; f < to; ++f) {
    sim.timeline().goTo(f);
    const int c = gazeValue<int>(a, "look_count");
    if (c != last) fn(f);
    last = c;
  }
}

}  // namespace gp::attention_test
