#include "agents/attention/attention_request.h"

#include <cstring>

#include "world/scene_file.h"
#include "world/world.h"

namespace gp {

std::string_view AttentionRequest::featureName() const {
  return std::string_view(feature.data(), strnlen(feature.data(), feature.size()));
}

void AttentionRequest::setFeature(std::string_view name) {
  if (name.size() >= feature.size())
    throw Error("attention request: feature name '" + std::string(name) + "' is longer than 31 characters");
  feature.fill('\0');
  std::memcpy(feature.data(), name.data(), name.size());
}

bool AttentionRequest::finite() const {
  return std::isfinite(point.x) && std::isfinite(point.y) && std::isfinite(point.z) && std::isfinite(minDistance) &&
         std::isfinite(interval) && std::isfinite(nextLookTime);
}

const char* requestStatusName(RequestStatus::Kind k) {
  switch (k) {
    case RequestStatus::Attended: return "attended";
    case RequestStatus::Rejected: return "rejected";
    case RequestStatus::Busy: return "busy";
    case RequestStatus::Removed: return "removed";
    case RequestStatus::Found: return "found";
  }
  return "?";
}

namespace {
template <class T>
Comm<T>& findOrAdd(CommBundle& b, const char* name, const T& init, const char* doc) {
  if (b.find(name)) return b.get<T>(name);
  return b.addContinuous<T>(name, init, {doc});
}
}  // namespace

RequestChannel RequestChannel::of(CommBundle& b) {
  auto& in = findOrAdd(b, "in", AttentionRequest{}, "attention requests: every write is one request (transient)");
  auto& status = findOrAdd(b, "status", std::vector<RequestStatus>{}, "this frame's notices to requesters (transient)");
  auto& locked = findOrAdd(b, "immediate_locked", false,
                           "an immediate request is being attended: new ones are refused as busy");
  in.setTransient(true);
  status.setTransient(true);
  return RequestChannel{in, status, locked};
}

std::vector<RequestStatus> RequestChannel::noticesFor(uint64_t requester) const {
  std::vector<RequestStatus> out;
  for (const RequestStatus& s : *status.ptr())
    if (s.requester == requester) out.push_back(s);
  return out;
}

AttentionRequest toAttentionRequest(const RequestDesc& d, const World& world, uint64_t requester, uint32_t id) {
  AttentionRequest r;
  switch (d.kind) {
    case RequestDesc::Immediate: r.kind = AttentionRequest::Immediate; break;
    case RequestDesc::Monitor: r.kind = AttentionRequest::Monitor; break;
    case RequestDesc::Purge: r.kind = AttentionRequest::Purge; break;
    case RequestDesc::Search: r.kind = AttentionRequest::Search; break;
  }
  switch (d.target) {
    case RequestDesc::None: r.target = AttentionRequest::NoTarget; break;
    case RequestDesc::Object: {
      const PhysicalObject* o = world.find(d.object);
      if (!o) throw Error("request at " + std::to_string(d.time) + " s: no object or actor '" + d.object + "'");
      r.target = AttentionRequest::Object;
      r.object = static_cast<int32_t>(o->index());
      break;
    }
    case RequestDesc::Location: r.target = AttentionRequest::Location; r.point = d.point; break;
    case RequestDesc::Local: r.target = AttentionRequest::Local; r.point = d.point; break;
  }
  r.glance = static_cast<int8_t>(d.glance);
  r.moveEyes = static_cast<int8_t>(d.move_eyes);
  if (d.min_distance) {
    r.hasMinDistance = true;
    r.minDistance = *d.min_distance;
  }
  if (d.interval) r.interval = *d.interval;
  r.nextLookTime = d.next_look_time.value_or(d.time);
  r.maxLooks = d.max_looks.value_or(0);
  if (!d.feature.empty()) r.setFeature(d.feature);
  r.requester = requester;
  r.id = id;
  return r;
}

}  // namespace gp
