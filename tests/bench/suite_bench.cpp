// The benchmark suite against the thesis's Table 7.1 (issue 9), on the project's own scenes.
// Rows that need behaviours not yet built are added as those land; docs/performance.md keeps the
// measured table. Every row runs in one process so ratios between rows hold on a noisy machine.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "agents/scene/simulation.h"

namespace gp {
namespace {

SceneDescription street(bool withActors) {
  SceneDescription s = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/street.json");
  if (!withActors) s.actors.clear();
  for (auto& o : s.objects) o.features.clear();
  return s;
}

// Computing frames of a scene, per frame; the timeline is reset when it reaches the end.
void advance(benchmark::State& st, const SceneDescription& scene) {
  Simulation sim(scene);
  const int n = sim.timeline().length();
  int f = 0;
  for (auto _ : st) {
    if (f == n) {
      st.PauseTiming();
      sim.timeline().invalidateFrom(0);
      f = 0;
      st.ResumeTiming();
    }
    sim.timeline().goTo(f++);
  }
  st.counters["actors"] = static_cast<double>(scene.actors.size());
  st.counters["objects"] = static_cast<double>(sim.world().size());
  st.counters["blob_bytes"] = static_cast<double>(sim.timeline().stats().lastBlobBytes);
  if (!scene.actors.empty()) {
    // What the cache holds (checkpoints whole, other frames delta-coded), and what it would hold
    // uncoded, per actor and cached frame.
    const FrameCache& c = sim.timeline().cache();
    const double actorFrames = static_cast<double>(scene.actors.size()) * static_cast<double>(std::max<size_t>(1, c.framesCached()));
    st.counters["cache_bytes_per_actor_frame"] = static_cast<double>(c.bytes()) / actorFrames;
    st.counters["raw_bytes_per_actor_frame"] = static_cast<double>(c.rawBytes()) / actorFrames;
  }
}

// Table 7.1 "walk scene without actor": the street's world alone.
void BM_StreetWithoutActor(benchmark::State& st) { advance(st, street(false)); }
BENCHMARK(BM_StreetWithoutActor)->Unit(benchmark::kMicrosecond);

// Table 7.1 "walk motion (curve following only)": one actor walking a four-point spline through an
// empty world - the walk generator, the mannequin and an attention manager with nothing to look at.
SceneDescription curveOnly() {
  SceneDescription s;
  s.fps = 25;
  s.frames = 500;
  ActorDesc a;
  a.id = "walker";
  a.destinations = {{0, 0, 6}, {4, 0, 10}, {8, 0, 6}, {8, 0, -2}};
  s.actors.push_back(a);
  return s;
}
void BM_WalkCurveFollowing(benchmark::State& st) { advance(st, curveOnly()); }
BENCHMARK(BM_WalkCurveFollowing)->Unit(benchmark::kMicrosecond);

// The street with its actors and every agent that exists so far.
void BM_StreetWithActors(benchmark::State& st) { advance(st, street(true)); }
BENCHMARK(BM_StreetWithActors)->Unit(benchmark::kMicrosecond);

// Scrub to a cached frame after computing N frames: must not grow with N.
void BM_ScrubToCachedFrame(benchmark::State& st) {
  SceneDescription s = street(true);
  s.frames = static_cast<int>(st.range(0));
  Simulation sim(s);
  sim.timeline().goTo(s.frames - 1);
  uint64_t k = 11;
  for (auto _ : st) {
    k = mix64(k);
    sim.timeline().goTo(static_cast<int>(k % static_cast<uint64_t>(s.frames)));
  }
  if (sim.timeline().stats().framesComputed != static_cast<uint64_t>(s.frames)) st.SkipWithError("a cached frame was recomputed");
  st.counters["frames_computed"] = s.frames;
}
BENCHMARK(BM_ScrubToCachedFrame)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gp
