#pragma once
// Determinism checks shared by the behaviour tests: a hash of a frame's snapshot, a recording of
// every frame's snapshot hash (and dump), and the check that cached frames restore and
// recomputed frames come out bit for bit as first computed.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "agents/scene/simulation.h"
#include "agents/timeline.h"

namespace gp::test {

// FNV-1a of a snapshot blob.
inline uint64_t stateHash(const std::vector<uint8_t>& v) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (uint8_t b : v) h = (h ^ b) * 0x100000001b3ULL;
  return h;
}

struct FrameRecording {
  std::vector<uint64_t> states;     // per frame, stateHash of the snapshot
  std::vector<std::string> dumps;   // per frame, the dump record (when recorded)
};

// Computes frames 0..frames-1 in order, recording each one's state (and its dump when `dumps`).
inline FrameRecording recordFrames(Simulation& sim, int frames, bool dumps = true) {
  FrameRecording r;
  for (int f = 0; f < frames; ++f) {
    sim.timeline().goTo(f);
    r.states.push_back(stateHash(sim.timeline().captureState()));
    if (dumps) r.dumps.push_back(sim.frameRecord().dump());
  }
  return r;
}

// Going to each of `cached` restores its recorded state; after invalidating from `from`, every
// later frame recomputes to its recorded state (and dump, when recorded).
inline void expectCachedAndRecomputedIdentical(Simulation& sim, const FrameRecording& r, std::initializer_list<int> cached,
                                               int from) {
  Timeline& t = sim.timeline();
  for (int f : cached) {
    t.goTo(f);
    EXPECT_EQ(stateHash(t.captureState()), r.states[static_cast<size_t>(f)]) << "cached frame " << f;
    if (!r.dumps.empty()) { EXPECT_EQ(sim.frameRecord().dump(), r.dumps[static_cast<size_t>(f)]) << "cached frame " << f; }
  }
  t.invalidateFrom(from);
  for (int f = from; f < static_cast<int>(r.states.size()); ++f) {
    t.goTo(f);
    ASSERT_EQ(stateHash(t.captureState()), r.states[static_cast<size_t>(f)]) << "recomputed frame " << f;
    if (!r.dumps.empty()) { ASSERT_EQ(sim.frameRecord().dump(), r.dumps[static_cast<size_t>(f)]) << "frame " << f; }
  }
}

}  // namespace gp::test
