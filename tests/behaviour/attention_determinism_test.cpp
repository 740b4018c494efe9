// The attention agents' private state is in the snapshots: a cached frame restores bit for bit,
// and frames recomputed after an invalidation equal the first computation bit for bit.
#include <gtest/gtest.h>

#include "attention_test_util.h"
#include "determinism_test_util.h"

namespace gp {
namespace {


TEST(AttentionDeterminism, CachedAndRecomputedFramesAreBitIdentical) {
  SceneDescription s = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/columns_look_around.json");
  s.frames = 150;
  Simulation sim(s);
  const test::FrameRecording rec = test::recordFrames(sim, 150, false);
  test::expectCachedAndRecomputedIdentical(sim, rec, {0, 37, 149, 5}, 40);
}

}  // namespace
}  // namespace gp
