#include "agents/navigation/search_walker.h"

#include "agents/timeline.h"
#include "comms/comm_bundle.h"

namespace gp {

namespace {
template <class T>
Comm<T>* commOf(CommBundle* b, const char* name) {
  CommBase* c = b ? b->find(name) : nullptr;
  return c && c->type() == typeid(T) ? static_cast<Comm<T>*>(c) : nullptr;
}
}  // namespace

SearchWalker::SearchWalker(Actor& actor, const Comm<glm::vec3>& destination, const Comm<int>& count, Comm<WalkRequest>& request)
    : Agent("search_walker." + actor.id()), destination_(destination), count_(count), request_(request) {}

void SearchWalker::advanceFrame(const FrameContext&) {
  const int n = count_.hasValue() ? *count_.ptr() : 0;
  if (n <= sent_) {
    if (n < sent_) sent_ = n;  // a new search starts counting again
    return;
  }
  sent_ = n;
  WalkRequest r;
  r.position = *destination_.ptr();
  r.position.y = 0.0f;
  if (r.finite()) request_.set(r);
}

void addSearchWalker(Timeline& t, Actor& actor) {
  CommBundle* s = actor.bundle().findChild("search");
  CommBundle* w = actor.bundle().findChild("walk");
  auto* dest = commOf<glm::vec3>(s, "destination");
  auto* count = commOf<int>(s, "destinations");
  auto* req = commOf<WalkRequest>(w, "request");
  if (dest && count && req) t.add<SearchWalker>(actor, *dest, *count, *req);
}

}  // namespace gp
