#include "world/event.h"

namespace gp {

const char* eventTypeName(EventType t) {
  static const char* names[] = {"attention_shift", "request_rejected", "collision_predicted", "walk_around", "step_over",
                                "stop_for", "speed_up_for", "resume", "arrived", "competence_start", "competence_contact",
                                "competence_end", "search_found", "bump", "imminent_in_path", "search_destination", "busy"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<size_t>(EventType::Count));
  return names[static_cast<size_t>(t)];
}

const char* eventReasonName(EventReason r) {
  static const char* names[] = {"none", "too_near", "occluded", "head_must_stay_still", "busy", "unknown_object"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<size_t>(EventReason::Count));
  return names[static_cast<size_t>(r)];
}

EventLog::EventLog(CommBundle& root)
    : comm_(root.addContinuous<std::vector<Event>>("events", std::vector<Event>{}, {"this frame's events"})) {
  comm_.setTransient(true);
}

void EventLog::add(const Event& e) {
  comm_.append(e);
}

}  // namespace gp
