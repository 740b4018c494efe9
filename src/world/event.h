#pragma once
// Events: what behaviours report about themselves, frame by frame (the dump's "events"). The log is
// a transient comm ("events"), emptied at the start of every frame and cached with it, so a scrub
// shows exactly the events of the frame shown. The vocabulary is listed in docs/dump-format.md.
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "comms/comm_bundle.h"

namespace gp {

enum class EventType : uint8_t {
  AttentionShift, RequestRejected, CollisionPredicted, WalkAround, StepOver, StopFor, SpeedUpFor, Resume,
  Arrived, CompetenceStart, CompetenceContact, CompetenceEnd, SearchFound, Bump, ImminentInPath, SearchDestination,
  Busy, Count
};
const char* eventTypeName(EventType t);

// Reasons a request is rejected (4.4.4), and other reason codes.
enum class EventReason : uint8_t { None, TooNear, Occluded, HeadMustStayStill, Busy, UnknownObject, Count };
const char* eventReasonName(EventReason r);

struct Event {
  EventType type = EventType::AttentionShift;
  EventReason reason = EventReason::None;
  int32_t actor = -1;    // object index of the actor's body, or -1
  int32_t object = -1;   // object index of what it concerns, or -1
  double value = NAN;    // a number the type defines (ttc in s for collision_predicted); NaN when none
  bool operator==(const Event& o) const {
    return type == o.type && reason == o.reason && actor == o.actor && object == o.object &&
           (value == o.value || (std::isnan(value) && std::isnan(o.value)));
  }
  bool finite() const { return true; }  // NaN here means "no value", never a computed NaN
  // Field by field, so the struct's padding never reaches the state blobs.
  void save(StateWriter& w) const {
    w.pod(type);
    w.pod(reason);
    w.pod(actor);
    w.pod(object);
    w.pod(value);
  }
  void load(StateReader& r) {
    r.pod(type);
    r.pod(reason);
    r.pod(actor);
    r.pod(object);
    r.pod(value);
  }
};

// The frame's event list. Writers append; readers see what earlier agents appended this frame.
class EventLog {
 public:
  explicit EventLog(CommBundle& root);
  void add(const Event& e);
  const std::vector<Event>& events() const { return *comm_.ptr(); }

 private:
  Comm<std::vector<Event>>& comm_;
};

}  // namespace gp
