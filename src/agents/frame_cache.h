#pragma once
// FrameCache: the state blob of every computed frame, under a memory budget. Over budget, frames
// that are not checkpoints are evicted, farthest from the frame being shown first; if only
// checkpoints remain, the checkpoint spacing doubles. Going to an evicted frame then recomputes from
// the nearest cached frame before it, which gives the same bits (the computation is deterministic).
#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

namespace gp {

class FrameCache {
 public:
  // budgetBytes: 0 means unlimited. checkpointInterval: frames between checkpoints (>= 1).
  explicit FrameCache(size_t budgetBytes = 0, int checkpointInterval = 16);

  void resize(int frames);  // the scene's length; drops frames beyond it
  bool has(int frame) const { return frame >= 0 && frame < static_cast<int>(blobs_.size()) && !blobs_[frame].empty(); }
  const std::vector<uint8_t>& get(int frame) const { return blobs_[frame]; }
  // Stores a frame's blob, then evicts as needed to stay within the budget.
  void store(int frame, std::vector<uint8_t>&& blob, int shownFrame);
  void dropFrom(int frame);  // frames >= frame are stale
  void clear() { dropFrom(0); }
  // The largest cached frame <= frame, or -1.
  int latestAtOrBefore(int frame) const;

  size_t bytes() const { return bytes_; }
  size_t budget() const { return budget_; }
  void setBudget(size_t bytes, int shownFrame);
  int checkpointInterval() const { return interval_; }
  size_t framesCached() const { return cached_.size(); }
  size_t evictions() const { return evictions_; }

 private:
  bool isCheckpoint(int f) const { return f % interval_ == 0; }
  void enforce(int shownFrame);
  void drop(int f);

  std::vector<std::vector<uint8_t>> blobs_;
  std::set<int> cached_;     // every cached frame
  std::set<int> evictable_;  // cached frames that are not checkpoints
  size_t bytes_ = 0, budget_ = 0, evictions_ = 0;
  int interval_ = 16;
};

}  // namespace gp
