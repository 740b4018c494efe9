#pragma once
// The monitor list (thesis 4.4.3, "Monitoring"): the array of monitor requests. When a look ends
// the request most past its next look time is taken; a look that starts at t sets its next look
// time to t + interval; a request goes when it has had its maximum number of looks, when its
// target is nearer than its minimum distance in front (it has passed behind), or when the agent
// that made it purges it.
#include <cstdint>
#include <optional>
#include <vector>

#include "agents/attention/attention_request.h"

namespace gp {

class MonitorList {
 public:
  struct Entry {
    AttentionRequest request;
    int32_t looks = 0;  // looks started so far
    int32_t pad_ = 0;   // no implicit padding: snapshots are bit-exact
    bool operator==(const Entry&) const = default;
  };

  // Adds a request (its nextLookTime < 0 means `now`). A request from the same requester for the
  // same target replaces the earlier one in its place (its looks counted afresh).
  void add(const AttentionRequest& r, double now);
  // Removes the requester's entries; with a target (object, location or local), only those for
  // that target. Returns how many went.
  int purge(uint64_t requester, const AttentionRequest& which);
  // The index of the entry most past its next look time at `now` (its nextLookTime <= now),
  // skipping `skip` (entries already tried this frame); empty when none is due.
  std::optional<size_t> mostOverdue(double now, const std::vector<size_t>& skip = {}) const;
  // A look at entry i starts at `now`: counts it and sets the next look time. Returns true when
  // the entry has now had its maximum looks (and was removed).
  bool looked(size_t i, double now);
  void remove(size_t i) { entries_.erase(entries_.begin() + static_cast<long>(i)); }

  const std::vector<Entry>& entries() const { return entries_; }
  size_t size() const { return entries_.size(); }
  void clear() { entries_.clear(); }

  void save(StateWriter& w) const { saveValue(w, entries_); }
  void load(StateReader& r) { loadValue(r, entries_); }

 private:
  std::vector<Entry> entries_;
};

}  // namespace gp
