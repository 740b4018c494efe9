#pragma once
// Timeline: computes the animation frame by frame and caches it (thesis A.1, keyframed caching).
//
// - goTo(f) shows frame f. A cached frame is restored from its blob without calling any agent.
//   A stale or evicted frame is recomputed from the first stale frame (or the nearest cached frame
//   before it), calling advanceFrame on every agent once per recomputed frame.
// - An edit (a key added, moved or removed, a const changed) stales the frames from the first frame
//   whose value changed; frames before it stay cached.
// - The state blob of a frame holds every continuous comm's value, the keyed comms that are held or
//   left (mode and driven value; the others follow their keys, so the keys and the frame give their
//   value) and every agent's snapshot, so restoring a frame restores everything.
// - Per frame, only keyed comms with two or more keys, or held or left, are re-evaluated: a prop
//   with one key costs nothing per frame.
// - Determinism: recomputation after any sequence of edits equals a fresh run, bit for bit, because
//   the state of frame f-1 plus the keys fully determine frame f and randomness is keyed.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "agents/agent.h"
#include "agents/frame_cache.h"
#include "comms/comm_bundle.h"

namespace gp {

struct TimelineConfig {
  double fps = 25.0;           // frames per second, > 0
  int length = 250;            // frames in the scene, >= 1
  uint64_t seed = 1;           // the scene seed for the keyed generator
  size_t cacheBudgetBytes = 0; // memory for cached frames; 0 = a quarter of physical memory
  int checkpointInterval = 16; // frames between checkpoints kept under memory pressure, >= 1
};

class Timeline final : public CommHost, public RandomSource {
 public:
  explicit Timeline(const TimelineConfig& cfg = {});
  ~Timeline() override;

  CommBundle& root() { return root_; }
  const CommBundle& root() const { return root_; }

  // Adds an agent (a structural change: the whole animation becomes stale). Names must be unique.
  template <class A, class... Args>
  A& add(Args&&... args) {
    auto a = std::make_unique<A>(std::forward<Args>(args)...);
    A& ref = *a;
    addAgent(std::move(a));
    return ref;
  }
  Agent& addAgent(std::unique_ptr<Agent> agent);
  void removeAgent(Agent& agent);
  Agent* findAgent(std::string_view name) const;
  size_t agentCount() const { return agents_.size(); }
  const std::vector<std::unique_ptr<Agent>>& agents() const { return agents_; }

  double fps() const { return fps_; }
  double dt() const { return 1.0 / fps_; }
  int length() const override { return length_; }
  uint64_t seed() const override { return seed_; }
  void setLength(int frames);
  void setSeed(uint64_t seed);
  double timeOf(int frame) const { return frame / fps_; }

  // Shows `frame`, computing what is needed. Throws gp::Error for a frame outside [0, length).
  void goTo(int frame);
  // Computes at most `maxFrames` frames towards `frame` (for a UI that computes in slices).
  // Returns true when `frame` is shown.
  bool stepTowards(int frame, int maxFrames);
  int frame() const { return frame_; }       // the frame whose state is loaded (-1: none yet)
  int validEnd() const { return validEnd_; } // frames [0, validEnd) are computed and current
  bool cached(int f) const { return f < validEnd_ && cache_.has(f); }

  void invalidateFrom(int frame) override;

  FrameCache& cache() { return cache_; }
  const FrameCache& cache() const { return cache_; }
  void setCacheBudget(size_t bytes) { cache_.setBudget(bytes, frame_); }

  struct Stats {
    uint64_t advanceCalls = 0;     // advanceFrame calls on agents
    uint64_t framesComputed = 0;   // frames computed (first time or again)
    uint64_t framesRestored = 0;   // frames restored from the cache without any agent call
    uint64_t lastBlobBytes = 0;    // size of the last frame's state blob
    int firstComputed = -1, lastComputed = -1;  // range of frames computed since resetStats()
  };
  const Stats& stats() const { return stats_; }
  void resetStats() { stats_ = Stats{}; }

  // CommHost / RandomSource
  bool computing() const override { return computing_; }
  int currentFrame() const override { return frame_; }
  uint64_t epoch() const override { return epoch_; }
  void deliver(Agent& agent, CommBase& comm) override;
  void registerComm(CommBase& c) override;
  void unregisterComm(CommBase& c) override;
  void keyedOffKeys(CommBase& c) override;
  void keyedShapeChanged() override;

  // Counts changes to which keyed comms are varying (two or more keys) and structural changes, so a
  // client that keeps its own list of moving things (the world's mobile objects) knows to rebuild it.
  uint64_t keyedShapeEpoch() const { return shapeEpoch_; }
  // Calls fn(comm) for each keyed comm that is held or left now (or was held during this frame).
  template <class Fn>
  void forEachOffKeys(Fn&& fn) const {
    for (uint32_t i : offKeys_) fn(*keyed_[i]);
  }

  // The live state as the cache would store it (tests compare these bit for bit).
  std::vector<uint8_t> captureState() const {
    std::vector<uint8_t> blob;
    snapshotInto(blob, nullptr);
    return blob;
  }

  FrameContext context(int frame) const { return FrameContext{frame, timeOf(frame), dt(), fps_}; }

 private:
  void structureChanged();
  void rebuildLists();
  void computeNext();          // computes frame_ + 1 from the loaded state of frame_
  void load(int frame);        // restores a cached frame
  void bringTo(int frame);     // loads the state of a frame < validEnd (cached, or replayed)
  // Writes every stateful comm's and agent's state into blob (cleared first, capacity kept).
  void snapshotInto(std::vector<uint8_t>& blob, std::vector<uint32_t>* segmentEnds) const;

  double fps_;
  int length_;
  uint64_t seed_;
  std::vector<std::unique_ptr<Agent>> agents_;
  std::map<std::string, Agent*, std::less<>> agentsByName_;  // addAgent's duplicate check was a scan:
                                                               // quadratic set-up for 1,000s of actors
  std::vector<Agent*> byPhase_[static_cast<int>(Phase::Count)];
  std::vector<CommBase*> comms_;
  std::vector<CommBase*> stateful_;    // continuous comms (their values are in every frame's blob)
  std::vector<CommBase*> keyed_;       // every keyed comm; CommBase::keyedIndex_ is its position
  std::vector<CommBase*> varying_;     // keyed comms with two or more keys
  std::vector<CommBase*> beginFrame_;  // per frame: varying keyed comms and transient continuous ones
  std::vector<CommBase*> beginAll_;    // at frame 0: every comm that needs beginFrame
  std::vector<uint32_t> offKeys_;      // keyed comms held or left (indices into keyed_, ascending)
  std::vector<uint32_t> offScratch_;   // offKeys_ copied for iteration (beginFrame may hold more)
  uint64_t shapeEpoch_ = 0;
  bool listsDirty_ = true;
  FrameCache cache_;
  std::vector<uint8_t> loadScratch_;     // a delta-coded frame decoded for loading
  std::vector<uint32_t> segmentEnds_;    // the segments of the last snapshot
  // The frame just computed, written here and copied into the cache at its exact size: one buffer
  // reused every frame rather than a fresh multi-megabyte blob, which fragmented the heap until the
  // process held twice the cache's budget.
  std::vector<uint8_t> snapshotBuf_;
  int frame_ = -1;
  bool loadedValid_ = false;  // the live state is that of frame_ and is current
  int validEnd_ = 0;
  bool computing_ = false;
  uint64_t epoch_ = 0;
  int deliverDepth_ = 0;
  bool dying_ = false;
  Stats stats_;
  CommBundle root_;  // last: destroyed first, while the lists it unregisters from still exist
};

}  // namespace gp
