#include "agents/attention/monitor_list.h"

namespace gp {

void MonitorList::add(const AttentionRequest& r, double now) {
  Entry e{r, 0, 0};
  if (e.request.nextLookTime < 0) e.request.nextLookTime = now;
  if (!(e.request.interval > 0)) e.request.interval = 1.0;
  // The same agent asking again to monitor the same target (peripheral vision, each time the object
  // comes back into the periphery) renews its request: two copies would only double the looks, and
  // in a crowd each actor's list grew without end.
  for (Entry& old : entries_) {
    const AttentionRequest& o = old.request;
    if (o.requester != r.requester || o.target != r.target) continue;
    if (r.target == AttentionRequest::Object ? o.object != r.object : o.point != r.point) continue;
    old = e;
    return;
  }
  entries_.push_back(e);
}

int MonitorList::purge(uint64_t requester, const AttentionRequest& which) {
  int n = 0;
  for (size_t i = entries_.size(); i-- > 0;) {
    const AttentionRequest& r = entries_[i].request;
    if (r.requester != requester) continue;
    if (which.target != AttentionRequest::NoTarget) {
      if (r.target != which.target) continue;
      if (which.target == AttentionRequest::Object && r.object != which.object) continue;
      if (which.target != AttentionRequest::Object && r.point != which.point) continue;
    }
    remove(i);
    ++n;
  }
  return n;
}

std::optional<size_t> MonitorList::mostOverdue(double now, const std::vector<size_t>& skip) const {
  std::optional<size_t> best;
  double bestLate = -1;
  for (size_t i = 0; i < entries_.size(); ++i) {
    bool skipped = false;
    for (size_t s : skip) skipped |= s == i;
    if (skipped) continue;
    const double late = now - entries_[i].request.nextLookTime;
    if (late >= -1e-9 && late > bestLate) {
      bestLate = late;
      best = i;
    }
  }
  return best;
}

bool MonitorList::looked(size_t i, double now) {
  Entry& e = entries_[i];
  ++e.looks;
  e.request.nextLookTime = now + e.request.interval;
  if (e.request.maxLooks > 0 && e.looks >= e.request.maxLooks) {
    remove(i);
    return true;
  }
  return false;
}

}  // namespace gp
