#include "agents/attention/scene_requests.h"

#include "agents/scene/simulation.h"

namespace gp {

SceneRequests::SceneRequests(Actor& actor, World& world, const std::vector<RequestDesc>& requests)
    : Agent("scene_requests." + actor.id()), channel_(RequestChannel::of(actor.bundle().child("requests"))), descs_(requests) {
  const double fps = world.timeline().fps();
  for (size_t i = 0; i < requests.size(); ++i) {
    const RequestDesc& d = requests[i];
    AttentionRequest r = toAttentionRequest(d, world, key(), static_cast<uint32_t>(i));
    if (d.kind == RequestDesc::Purge && d.target == RequestDesc::None) r.target = AttentionRequest::NoTarget;
    requests_.push_back(Timed{secondsToFrame(d.time, fps), r});
  }
}

void SceneRequests::advanceFrame(const FrameContext& ctx) {
  for (const Timed& t : requests_)
    if (t.frame == ctx.frame) channel_.in.set(t.request);
}

}  // namespace gp
