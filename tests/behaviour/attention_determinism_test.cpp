// The attention agents' private state is in the snapshots: a cached frame restores bit for bit,
// and frames recomputed after an invalidation equal the first computation bit for bit.
#include <gtest/gtest.h>

#include "attention_test_util.h"

namespace gp {
namespace {

uint64_t hashOf(const std::vector<uint8_t>& v) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (uint8_t b : v) h = (h ^ b) * 0x100000001b3ULL;
  return h;
}

TEST(AttentionDeterminism, CachedAndRecomputedFramesAreBitIdentical) {
  SceneDescription s = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/columns_look_around.json");
  s.frames = 150;
  Simulation sim(s);
  Timeline& t = sim.timeline();
  std::vector<uint64_t> ref;
  for (int f = 0; f < 150; ++f) {
    t.goTo(f);
    ref.push_back(hashOf(t.captureState()));
  }
  for (int f : {0, 37, 149, 5}) {
    t.goTo(f);
    EXPECT_EQ(hashOf(t.captureState()), ref[static_cast<size_t>(f)]) << "cached frame " << f;
  }
  t.invalidateFrom(40);
  for (int f = 40; f < 150; ++f) {
    t.goTo(f);
    ASSERT_EQ(hashOf(t.captureState()), ref[static_cast<size_t>(f)]) << "recomputed frame " << f;
  }
}

}  // namespace
}  // namespace gp
