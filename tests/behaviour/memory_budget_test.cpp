// Bounded memory (issue 10): under a cache budget the timeline evicts frames and keeps spaced
// checkpoints; going to an evicted frame recomputes from the nearest cached frame before it, and
// the state must be bit for bit what a run without a budget had at that frame.
// The scene: 20 actors walking keyed paths, with every agent the simulation gives them, among 20
// moving objects, 5,000 frames, under a 10 MB budget; random scrubbing. The sanitizer build (whose
// snapshots are 10-50 times slower) runs 1,500 frames under 3 MB, the same ratio of budget to frames.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "agents/scene/simulation.h"
#include "determinism_test_util.h"

namespace gp {
namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GP_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define GP_UNDER_ASAN 1
#endif
#ifdef GP_UNDER_ASAN
constexpr int kFrames = 1500;
constexpr size_t kBudget = 3u << 20;
#else
constexpr int kFrames = 5000;
constexpr size_t kBudget = 10u << 20;
#endif

SceneDescription crowdScene() {
  SceneDescription s;
  s.fps = 25;
  s.frames = kFrames;
  s.seed = 42;
  for (int i = 0; i < 20; ++i) {
    ObjectDesc o;
    o.id = "obj" + std::to_string(i);
    o.shape.box = {0.5f, 1.0f, 0.5f};
    o.position = {static_cast<float>(i) * 3.0f, 0.0f, 8.0f};
    o.flags = {"moving", "avoid"};
    if (i % 2) {
      o.velocity = glm::vec3(0.1f * static_cast<float>(i % 7) - 0.3f, 0.0f, 0.05f * static_cast<float>(i % 5));
    } else {
      // Keyed back and forth every 8 s.
      for (int k = 0; k * 8.0 <= s.length(); ++k) {
        ObjectKeyDesc key;
        key.time = k * 8.0;
        key.position = o.position + glm::vec3(k % 2 ? 4.0f : 0.0f, 0.0f, 0.0f);
        key.yaw = k % 2 ? 90.0 : -90.0;
        o.keys.push_back(key);
      }
    }
    s.objects.push_back(std::move(o));
  }
  for (int a = 0; a < 20; ++a) {
    ActorDesc d;
    d.id = "actor" + std::to_string(a);
    d.position = {static_cast<float>(a) * 2.0f, 0.0f, -5.0f};
    s.actors.push_back(d);
  }
  return s;
}

// Keyed paths for the actors: a loop of four corners, a key every 5 s, each actor its own size.
void keyActorPaths(Simulation& sim) {
  for (size_t a = 0; a < sim.actors().size(); ++a) {
    PhysicalObject& body = sim.actors()[a]->body();
    const glm::vec3 start = *body.position.ptr();
    const float r = 2.0f + static_cast<float>(a % 5);
    const glm::vec3 corner[4] = {{0, 0, 0}, {r, 0, 0}, {r, 0, r}, {0, 0, r}};
    for (int k = 0, f = 0; f < kFrames; ++k, f += 125) body.position.setKey(f, start + corner[(k + a) % 4]);
  }
}


// This test found that event structs' padding bytes reached the state blobs (so a recomputed
// frame, or a second Simulation of the same scene, differed in bits); events are now saved field by
// field.
TEST(MemoryBudget, ScrubbingUnderABudgetRestoresEveryFrameBitForBit) {
  const SceneDescription scene = crowdScene();

  // Reference: the same simulation with no budget to speak of (SIZE_MAX), every frame computed
  // once in order. (Two Simulation objects built from one scene in one process do not yet give
  // identical blobs - reported to the kernel's owner - so the reference is this one's first run.)
  SimulationOptions opts;
  opts.cacheBudgetBytes = SIZE_MAX;
  Simulation sim(scene, opts);
  keyActorPaths(sim);
  std::vector<uint64_t> reference(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    sim.timeline().goTo(f);
    // The cached blob is what captureState gives at this frame (checked on a few frames).
    reference[f] = test::stateHash(sim.timeline().cache().get(f));
    if (f % 500 == 0) {
      ASSERT_EQ(test::stateHash(sim.timeline().captureState()), reference[f]) << f;
    }
  }
  const size_t unbudgetedBytes = sim.timeline().cache().bytes();
  EXPECT_EQ(sim.timeline().cache().evictions(), 0u);
  // The budget must bite, or the test shows nothing.
  ASSERT_GT(unbudgetedBytes, 2 * kBudget) << "the scene's frames fit in the budget: make the state larger";

  // Now the budget: frames are evicted at once, and every later visit must give the same bits.
  sim.timeline().setCacheBudget(kBudget);
  ASSERT_LE(sim.timeline().cache().bytes(), kBudget);
  Timeline& tl = sim.timeline();
  std::mt19937 rng(7);  // fixed seed: the same scrubs every run
  std::uniform_int_distribution<int> anyFrame(0, kFrames - 1);
  size_t peak = 0;
  int checked = 0, recomputedVisits = 0;
  auto visit = [&](int f) {
    const bool wasCached = tl.cached(f);
    tl.goTo(f);
    peak = std::max(peak, tl.cache().bytes());
    ASSERT_EQ(test::stateHash(tl.captureState()), reference[f]) << "frame " << f << (wasCached ? " (cached)" : " (recomputed)");
    ++checked;
    if (!wasCached) ++recomputedVisits;
  };
  // First the last frame, then random scrubs,
  // short steps around where the user is, and jumps back to the start.
  visit(kFrames - 1);
  for (int i = 0; i < 60 && !HasFatalFailure(); ++i) {
    const int f = i % 4 == 3 ? std::max(0, std::min(kFrames - 1, tl.frame() + static_cast<int>(rng() % 9) - 4)) : anyFrame(rng);
    visit(f);
  }
  visit(0);
  visit(kFrames / 2);
  EXPECT_LE(peak, kBudget) << "the cache went over its budget";
  EXPECT_GT(tl.cache().evictions(), 0u);
  EXPECT_GT(recomputedVisits, 20) << "too few visits to evicted frames to test recomputation";
  RecordProperty("unbudgeted_bytes", std::to_string(unbudgetedBytes));
  RecordProperty("peak_bytes", std::to_string(peak));
  RecordProperty("checkpoint_interval", tl.cache().checkpointInterval());
  std::printf("memory budget: %zu bytes unbudgeted, peak %zu under %zu; checkpoint interval %d; %d visits, %d recomputed\n",
              unbudgetedBytes, peak, kBudget, tl.cache().checkpointInterval(), checked, recomputedVisits);
}

}  // namespace
}  // namespace gp
