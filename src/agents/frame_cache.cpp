#include "agents/frame_cache.h"

#include <cstdlib>

namespace gp {

FrameCache::FrameCache(size_t budgetBytes, int checkpointInterval)
    : budget_(budgetBytes), interval_(checkpointInterval < 1 ? 1 : checkpointInterval) {}

void FrameCache::resize(int frames) {
  dropFrom(frames);
  blobs_.resize(static_cast<size_t>(frames));
}

void FrameCache::drop(int f) {
  auto& b = blobs_[f];
  bytes_ -= b.size();
  std::vector<uint8_t>().swap(b);
  cached_.erase(f);
  evictable_.erase(f);
}

void FrameCache::store(int frame, std::vector<uint8_t>&& blob, int shownFrame) {
  if (frame < 0 || frame >= static_cast<int>(blobs_.size())) return;
  if (has(frame)) drop(frame);
  bytes_ += blob.size();
  blobs_[frame] = std::move(blob);
  cached_.insert(frame);
  if (!isCheckpoint(frame)) evictable_.insert(frame);
  enforce(shownFrame);
}

void FrameCache::dropFrom(int frame) {
  if (frame < 0) frame = 0;
  while (!cached_.empty() && *cached_.rbegin() >= frame) drop(*cached_.rbegin());
}

int FrameCache::latestAtOrBefore(int frame) const {
  auto it = cached_.upper_bound(frame);
  if (it == cached_.begin()) return -1;
  return *std::prev(it);
}

void FrameCache::setBudget(size_t bytes, int shownFrame) {
  budget_ = bytes;
  enforce(shownFrame);
}

void FrameCache::enforce(int shownFrame) {
  if (budget_ == 0) return;
  while (bytes_ > budget_) {
    if (evictable_.empty()) {
      if (cached_.size() <= 1 || interval_ > (1 << 28)) {
        // A single frame larger than the budget: keep nothing but what was just asked for.
        if (cached_.size() <= 1) return;
      }
      interval_ *= 2;
      for (int f : cached_)
        if (!isCheckpoint(f)) evictable_.insert(f);
      continue;
    }
    const int lo = *evictable_.begin(), hi = *evictable_.rbegin();
    const int victim = std::abs(lo - shownFrame) >= std::abs(hi - shownFrame) ? lo : hi;
    drop(victim);
    ++evictions_;
  }
}

}  // namespace gp
