#pragma once
// FrameCache: the state blob of every computed frame, under a memory budget. Over budget, frames
// that are not checkpoints are evicted, farthest from the frame being shown first; if only
// checkpoints remain, the checkpoint spacing doubles. Going to an evicted frame then recomputes from
// the nearest cached frame before it, which gives the same bits (the computation is deterministic).
//
// Frames are stored as deltas. A checkpoint frame keeps its blob whole; any other frame is coded
// against the checkpoint at or before it (its base): most of an actor's state (parameters, lists,
// monitor requests) does not change within a few frames, and what does change (poses, times) often
// keeps its high bytes. The blob is cut into the segments its writers produced (one per stateful comm
// and agent); runs of segments with the same length as the base's are coded as runs of unchanged
// bytes and literal bytes; a segment whose length changed (a list grew) is coded on its own, its
// start against the base segment's start and its end against the base segment's end, so one
// growing list does not shift the comparison of everything after it. A delta depends on its base
// only, never on another delta: evicting a frame never breaks another, and decoding one frame reads
// two blobs. Dropping a base drops the frames coded against it.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <set>
#include <span>
#include <vector>

#include "agents/cache_arena.h"

namespace gp {

class FrameCache {
 public:
  // budgetBytes: 0 means unlimited. checkpointInterval: frames between checkpoints (>= 1).
  explicit FrameCache(size_t budgetBytes = 0, int checkpointInterval = 16);

  void resize(int frames);  // the scene's length; drops frames beyond it
  bool has(int frame) const {
    return frame >= 0 && frame < static_cast<int>(entries_.size()) && entries_[frame].stored;
  }
  // The frame's blob, decoded into `scratch` when it is a delta (the span stays valid until the
  // next call with the same scratch or the next change to the cache).
  std::span<const uint8_t> view(int frame, std::vector<uint8_t>& scratch) const;
  std::vector<uint8_t> get(int frame) const;  // a decoded copy
  // Stores a copy of a frame's blob (at its exact size, whole or coded), then evicts as needed to
  // stay within the budget. segmentEnds: the end offset of each segment of the blob, ascending, the
  // last equal to its size (empty: one segment).
  void store(int frame, std::span<const uint8_t> blob, int shownFrame, std::span<const uint32_t> segmentEnds = {});
  void dropFrom(int frame);  // frames >= frame are stale
  void clear() { dropFrom(0); }
  // The largest cached frame <= frame, or -1.
  int latestAtOrBefore(int frame) const;

  size_t bytes() const { return bytes_; }        // memory held by the stored frames (allocated capacity)
  size_t rawBytes() const { return rawBytes_; }  // what the cached frames would take uncoded
  size_t budget() const { return budget_; }
  void setBudget(size_t bytes, int shownFrame);
  int checkpointInterval() const { return interval_; }
  size_t framesCached() const { return cached_.size(); }
  size_t evictions() const { return evictions_; }
  // Frames stored as deltas against a base (the rest are whole).
  size_t deltaFrames() const { return deltas_; }

 private:
  struct Entry {
    uint8_t* data = nullptr;         // the whole blob, or its delta coding (in arena_)
    uint32_t size = 0;               // bytes at data
    std::vector<uint32_t> segEnds;   // whole blobs only: segment end offsets
    uint32_t rawSize = 0;            // bytes of the decoded blob
    int32_t base = -1;               // the frame this is coded against; -1: whole
    int32_t dependents = 0;          // frames coded against this one
    bool stored = false;
  };
  bool isCheckpoint(int f) const { return f % interval_ == 0; }
  size_t footprint(const Entry& e) const;
  void enforce(int shownFrame);
  void drop(int f);

  std::span<const uint8_t> bytesOf(const Entry& e) const { return {e.data, e.size}; }
  void setData(Entry& e, std::span<const uint8_t> bytes);

  CacheArena arena_;  // before entries_: the entries' data lives in it
  std::vector<Entry> entries_;
  std::set<int> cached_;     // every cached frame
  std::set<int> evictable_;  // cached frames that are not checkpoints
  std::unique_ptr<uint8_t[]> code_;  // a delta being coded, reused (copied out at its exact size)
  size_t codeCapacity_ = 0;          // bytes at code_
  size_t bytes_ = 0, rawBytes_ = 0, budget_ = 0, evictions_ = 0, deltas_ = 0;
  int interval_ = 16;
};

}  // namespace gp
