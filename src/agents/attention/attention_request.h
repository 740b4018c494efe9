#pragma once
// Attention requests (thesis 4.4.2): what other agents, the scene file and the GUI send the
// attention manager, and the notices it sends back. Both are plain values carried by comms:
//   actors.<id>.requests.in      Comm<AttentionRequest>, transient: every write is one request
//                                (several agents may write in one frame; each write arrives)
//   actors.<id>.requests.status  Comm<std::vector<RequestStatus>>, transient: this frame's notices
//                                (attended, rejected with a reason, busy, removed, found)
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "comms/comm_bundle.h"
#include "world/event.h"

namespace gp {

struct RequestDesc;
class World;

struct AttentionRequest {
  enum Kind : uint8_t {
    None,        // nothing (the comm's value before any write)
    Immediate,   // attend now, interrupting the current look (4.4.3)
    Monitor,     // look now and then, every `interval` seconds
    Purge,       // remove the requester's monitor requests (all, or those for this target)
    Search,      // search for objects with `feature`
    StopSearch,  // stop the requester's search
    Aware,       // no look: only add the object to the aware list (peripheral vision)
  };
  enum Target : uint8_t { NoTarget, Object, Location, Local };

  // Laid out without implicit padding (every byte is a field), so snapshots of it are bit-exact.
  double minDistance = 0;         // m, signed along the actor's forward (negative: behind allowed)
  double interval = 1;            // s, > 0, between monitor looks
  double nextLookTime = -1;       // s, first monitor look; negative: as soon as possible
  uint64_t requester = 0;         // the requesting agent's key (Agent::key()); 0: anonymous
  glm::vec3 point{0.0f};          // m, world (Location); direction relative to the body (Local)
  int32_t object = -1;            // object index in the World (Target::Object)
  int32_t maxLooks = 0;           // monitor looks before removal; 0: unlimited
  uint32_t id = 0;                // the requester's own number for this request (echoed in notices)
  Kind kind = None;
  Target target = NoTarget;
  int8_t glance = -1;             // -1 don't care, 0 gaze, 1 glance
  int8_t moveEyes = -1;           // -1 don't care, 0 attention shift only, 1 move the eyes
  bool hasMinDistance = false;    // false: no minimum distance
  std::array<uint8_t, 3> pad_{};
  std::array<char, 32> feature{}; // search: the feature name, NUL-terminated

  std::string_view featureName() const;
  void setFeature(std::string_view name);  // throws gp::Error if longer than 31 characters
  bool operator==(const AttentionRequest&) const = default;
  bool finite() const;
};

struct RequestStatus {
  enum Kind : uint8_t { Attended, Rejected, Busy, Removed, Found };
  uint64_t requester = 0;
  uint32_t id = 0;
  int32_t object = -1;  // the object concerned (Found: the object found), or -1
  Kind status = Attended;
  EventReason reason = EventReason::None;
  std::array<uint8_t, 6> pad_{};
  bool operator==(const RequestStatus&) const = default;
};
static_assert(sizeof(AttentionRequest) == 96 && sizeof(RequestStatus) == 24, "no implicit padding");
const char* requestStatusName(RequestStatus::Kind k);

// The comms of one actor's request channel (bundle actors.<id>.requests).
struct RequestChannel {
  Comm<AttentionRequest>& in;
  Comm<std::vector<RequestStatus>>& status;
  Comm<bool>& immediateLocked;  // continuous: an immediate request's look is in progress
  // Creates the comms in `bundle`, or finds them if they exist.
  static RequestChannel of(CommBundle& bundle);
  // The notices addressed to `requester` this frame.
  std::vector<RequestStatus> noticesFor(uint64_t requester) const;
};

// A scene-file request as an attention request. Throws gp::Error naming the object when it is
// not in the world.
AttentionRequest toAttentionRequest(const RequestDesc& d, const World& world, uint64_t requester, uint32_t id);

}  // namespace gp
