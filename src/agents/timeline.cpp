#include "agents/timeline.h"

#include <unistd.h>

#include <algorithm>
#include <cassert>

namespace gp {
namespace {

// Asks for the first four cache lines of an object (a comm: 150-250 bytes) ahead of its use.
void prefetchObject(const void* p) {
  const auto* b = static_cast<const char*>(p);
  for (int line = 0; line < 4; ++line) __builtin_prefetch(b + 64 * line);
}

}  // namespace

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::World: return "world";
    case Phase::Perception: return "perception";
    case Phase::Attention: return "attention";
    case Phase::Behaviour: return "behaviour";
    case Phase::Motion: return "motion";
    case Phase::Hands: return "hands";
    case Phase::Record: return "record";
    case Phase::Count: break;
  }
  return "?";
}

RandomStream Agent::random(std::string_view stream) const {
  return RandomStream(timeline_, key_, nameKey(stream));
}

static size_t defaultBudget() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || size <= 0) return size_t{1} << 30;
  return static_cast<size_t>(pages) * static_cast<size_t>(size) / 4;
}

Timeline::Timeline(const TimelineConfig& cfg)
    : fps_(cfg.fps),
      length_(cfg.length),
      seed_(cfg.seed),
      cache_(cfg.cacheBudgetBytes ? cfg.cacheBudgetBytes : defaultBudget(), cfg.checkpointInterval),
      root_(*this, "") {
  if (!(cfg.fps > 0) || cfg.fps > 1000) throw Error("timeline: fps must be in (0, 1000], got " + std::to_string(cfg.fps));
  if (cfg.length < 1) throw Error("timeline: the scene needs at least 1 frame, got " + std::to_string(cfg.length));
  cache_.resize(length_);
}

Timeline::~Timeline() {
  // Comms are destroyed with root_ (after agents); they must not call back into a dead host.
  dying_ = true;
  agentsByName_.clear();
  agents_.clear();
  comms_.clear();
}

Agent& Timeline::addAgent(std::unique_ptr<Agent> agent) {
  assert(!computing_ && "agents are added between frames");
  if (findAgent(agent->name())) throw Error("an agent named '" + agent->name() + "' already exists");
  agent->timeline_ = this;
  agent->index_ = static_cast<uint32_t>(agents_.size());
  agentsByName_.emplace(agent->name(), agent.get());
  agents_.push_back(std::move(agent));
  structureChanged();
  return *agents_.back();
}

void Timeline::removeAgent(Agent& agent) {
  assert(!computing_);
  auto it = std::find_if(agents_.begin(), agents_.end(), [&](const auto& p) { return p.get() == &agent; });
  if (it == agents_.end()) return;
  for (CommBase* c : comms_) c->unsubscribe(agent);
  agentsByName_.erase(agent.name());
  agents_.erase(it);
  for (size_t i = 0; i < agents_.size(); ++i) agents_[i]->index_ = static_cast<uint32_t>(i);
  structureChanged();
}

Agent* Timeline::findAgent(std::string_view name) const {
  const auto it = agentsByName_.find(name);
  return it == agentsByName_.end() ? nullptr : it->second;
}

void Timeline::setLength(int frames) {
  if (frames < 1) throw Error("timeline: the scene needs at least 1 frame, got " + std::to_string(frames));
  length_ = frames;
  cache_.resize(frames);
  if (validEnd_ > frames) validEnd_ = frames;
  if (frame_ >= frames) {
    frame_ = -1;
    loadedValid_ = false;
  }
}

void Timeline::setSeed(uint64_t seed) {
  if (seed == seed_) return;
  seed_ = seed;
  invalidateFrom(0);
}

void Timeline::registerComm(CommBase& c) {
  comms_.push_back(&c);
  structureChanged();
}

void Timeline::unregisterComm(CommBase& c) {
  if (dying_) return;
  comms_.erase(std::remove(comms_.begin(), comms_.end(), &c), comms_.end());
  structureChanged();
}

void Timeline::structureChanged() {
  listsDirty_ = true;
  ++shapeEpoch_;
  invalidateFrom(0);
}

void Timeline::keyedShapeChanged() {
  listsDirty_ = true;
  ++shapeEpoch_;
}

void Timeline::keyedOffKeys(CommBase& c) {
  // With the lists out of date, rebuildLists finds the comm by its mode.
  if (listsDirty_ || c.keyedIndex_ == UINT32_MAX || c.offKeysListed_) return;
  c.offKeysListed_ = true;
  offKeys_.insert(std::upper_bound(offKeys_.begin(), offKeys_.end(), c.keyedIndex_), c.keyedIndex_);
}

void Timeline::rebuildLists() {
  stateful_.clear();
  keyed_.clear();
  varying_.clear();
  beginFrame_.clear();
  beginAll_.clear();
  offKeys_.clear();
  for (CommBase* c : comms_) {
    if (c->needsBeginFrame()) beginAll_.push_back(c);
    if (c->kind() == CommKind::Keyed) {
      c->keyedIndex_ = static_cast<uint32_t>(keyed_.size());
      c->offKeysListed_ = !c->keyedFollowing();
      if (c->offKeysListed_) offKeys_.push_back(c->keyedIndex_);
      keyed_.push_back(c);
      if (c->keyedVarying()) {
        varying_.push_back(c);
        beginFrame_.push_back(c);
      }
    } else if (c->stateful()) {
      stateful_.push_back(c);
      if (c->needsBeginFrame()) beginFrame_.push_back(c);
    }
  }
  for (auto& v : byPhase_) v.clear();
  for (const auto& a : agents_) byPhase_[static_cast<int>(a->phase())].push_back(a.get());
  listsDirty_ = false;
}

void Timeline::invalidateFrom(int frame) {
  if (frame < 0) frame = 0;
  if (frame < validEnd_) validEnd_ = frame;
  cache_.dropFrom(frame);
  if (frame_ >= frame) loadedValid_ = false;
}

void Timeline::deliver(Agent& agent, CommBase& comm) {
  // Writes outside a frame's computation (edits) are not events: agents see them by recomputing.
  if (!computing_) return;
  assert(deliverDepth_ < 64 && "param-changed triggers recurse without end");
  ++deliverDepth_;
  agent.paramChanged(comm);
  --deliverDepth_;
}

void Timeline::snapshotInto(std::vector<uint8_t>& blob, std::vector<uint32_t>* segmentEnds) const {
  blob.clear();
  blob.reserve(stats_.lastBlobBytes + 64);
  StateWriter w(blob);
  // One segment per writer, so the cache can compare a frame with its base writer by writer.
  if (segmentEnds) segmentEnds->clear();
  auto cut = [&] {
    if (segmentEnds) segmentEnds->push_back(static_cast<uint32_t>(w.size()));
  };
  // The comms lie wherever their bundles allocated them, 150-250 bytes each, and the walk through
  // them was a cache miss per comm (three quarters of the snapshot's own time at 1,000 actors):
  // fetching a few ahead overlaps the misses.
  constexpr size_t kAhead = 8;
  const auto fetch = prefetchObject;
  const size_t nStateful = stateful_.size();
  for (size_t i = 0; i < nStateful; ++i) {
    if (i + kAhead < nStateful) fetch(stateful_[i + kAhead]);
    stateful_[i]->saveState(w);
    cut();
  }
  // Keyed comms off their keys, as (index, state); the others' state is implied by their keys.
  uint32_t off = 0;
  for (uint32_t i : offKeys_) off += keyed_[i]->keyedFollowing() ? 0 : 1;
  w.pod<uint32_t>(off);
  for (uint32_t i : offKeys_) {
    if (keyed_[i]->keyedFollowing()) continue;
    w.pod<uint32_t>(i);
    keyed_[i]->saveState(w);
  }
  cut();
  for (size_t i = 0; i < agents_.size(); ++i) {
    if (i + kAhead < agents_.size()) fetch(agents_[i + kAhead].get());
    agents_[i]->saveState(w);
    cut();
  }
  w.finish();
  if (blob.size() > UINT32_MAX) throw Error("a frame's state is larger than 4 GB");
}

void Timeline::load(int frame) {
  if (listsDirty_) rebuildLists();
  const auto blob = cache_.view(frame, loadScratch_);
  StateReader r(blob.data(), blob.size());
  // The keyed comms held or left now go back to their keys unless the frame says otherwise.
  for (uint32_t i : offKeys_) {
    keyed_[i]->restoreKeyed(frame);
    keyed_[i]->offKeysListed_ = false;
  }
  offKeys_.clear();
  for (size_t i = 0; i < stateful_.size(); ++i) {
    if (i + 8 < stateful_.size()) prefetchObject(stateful_[i + 8]);  // as in snapshotInto
    stateful_[i]->loadState(r, frame);
  }
  const uint32_t off = r.pod<uint32_t>();
  for (uint32_t k = 0; k < off; ++k) {
    const uint32_t i = r.pod<uint32_t>();
    assert(i < keyed_.size() && (offKeys_.empty() || i > offKeys_.back()) && "a frame lists a keyed comm out of order");
    keyed_[i]->loadState(r, frame);
    keyed_[i]->offKeysListed_ = true;
    offKeys_.push_back(i);
  }
  for (CommBase* c : varying_) c->refreshKeyed(frame);
  for (const auto& a : agents_) a->loadState(r);
  assert(r.atEnd() && "a comm or agent read back a different amount of state than it saved");
  frame_ = frame;
  loadedValid_ = true;
  ++stats_.framesRestored;
}

void Timeline::computeNext() {
  if (listsDirty_) rebuildLists();
  const int f = loadedValid_ ? frame_ + 1 : 0;
  assert(f < length_);
  computing_ = true;
  frame_ = f;
  ++epoch_;
  try {
    if (f == 0) {
      for (CommBase* c : comms_) c->resetToStart();
      for (uint32_t i : offKeys_) keyed_[i]->offKeysListed_ = false;
      offKeys_.clear();
      for (const auto& a : agents_) a->reset();
      for (CommBase* c : beginAll_) c->beginFrame(f);
    } else {
      for (CommBase* c : beginFrame_) c->beginFrame(f);
      // Held or left comms look for a key at this frame (which takes them back); the varying ones
      // were just done. A copy, since a param-changed trigger may hold another comm.
      offScratch_.assign(offKeys_.begin(), offKeys_.end());
      for (uint32_t i : offScratch_)
        if (!keyed_[i]->keyedVarying()) keyed_[i]->beginFrame(f);
    }
    const FrameContext ctx = context(f);
    for (auto& phase : byPhase_) {
      for (Agent* a : phase) {
        a->advanceFrame(ctx);
        ++stats_.advanceCalls;
      }
    }
  } catch (...) {
    // A frame that failed half way is not a state: forget it, keep what came before.
    computing_ = false;
    loadedValid_ = false;
    frame_ = -1;
    invalidateFrom(f);
    throw;
  }
  computing_ = false;
  loadedValid_ = true;
  ++stats_.framesComputed;
  if (stats_.firstComputed < 0 || f < stats_.firstComputed) stats_.firstComputed = f;
  stats_.lastComputed = std::max(stats_.lastComputed, f);
  // Comms back on their keys leave the held/left list (their state is implied again).
  offKeys_.erase(std::remove_if(offKeys_.begin(), offKeys_.end(),
                                [&](uint32_t i) {
                                  if (!keyed_[i]->keyedFollowing()) return false;
                                  keyed_[i]->offKeysListed_ = false;
                                  return true;
                                }),
                 offKeys_.end());
  snapshotInto(snapshotBuf_, &segmentEnds_);
  stats_.lastBlobBytes = snapshotBuf_.size();
  cache_.store(f, snapshotBuf_, f, segmentEnds_);
  if (f >= validEnd_) validEnd_ = f + 1;
}

void Timeline::bringTo(int frame) {
  assert(frame < validEnd_);
  if (frame_ == frame && loadedValid_) return;
  if (cache_.has(frame)) {
    load(frame);
    return;
  }
  // Evicted: replay from the nearest cached frame before it (or from the start).
  const int c = cache_.latestAtOrBefore(frame);
  if (c >= 0) {
    load(c);
  } else {
    loadedValid_ = false;
    frame_ = -1;
  }
  while (!(loadedValid_ && frame_ == frame)) computeNext();
}

void Timeline::goTo(int frame) {
  if (frame < 0 || frame >= length_)
    throw Error("frame " + std::to_string(frame) + " is outside the scene's frames 0.." + std::to_string(length_ - 1));
  if (listsDirty_) rebuildLists();
  if (frame < validEnd_) {
    bringTo(frame);
    return;
  }
  if (validEnd_ > 0) {
    bringTo(validEnd_ - 1);
  } else {
    loadedValid_ = false;
    frame_ = -1;
  }
  while (frame_ < frame || !loadedValid_) computeNext();
}

bool Timeline::stepTowards(int frame, int maxFrames) {
  if (frame < 0 || frame >= length_)
    throw Error("frame " + std::to_string(frame) + " is outside the scene's frames 0.." + std::to_string(length_ - 1));
  if (frame < validEnd_) {
    bringTo(frame);
    return true;
  }
  if (validEnd_ > 0) {
    bringTo(validEnd_ - 1);
  } else {
    loadedValid_ = false;
    frame_ = -1;
  }
  for (int i = 0; i < maxFrames && (frame_ < frame || !loadedValid_); ++i) computeNext();
  return loadedValid_ && frame_ == frame;
}

}  // namespace gp
