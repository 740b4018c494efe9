// The authoring window's responsiveness (issue 8): the longest time the UI thread waits on the
// simulation in one UI frame while an edit's stale frames are recomputed in a 100-actor scene.
// The viewer calls SceneViewerModel::update -> Document::computeSlice(frame, budget) once per UI
// frame with an 8 ms budget; here the same call is timed without a window (rendering time under
// software GL is measured separately by the render benchmarks). Counters:
//   max_wait_ms   the longest single update() call (the target is < 5 ms with a 4 ms budget)
//   mean_wait_ms  its mean
//   frame_ms      the mean simulation time of one recomputed frame
//   ui_frames     update() calls until every stale frame was recomputed
// GEPPETTO_BENCH_SMOKE=1 (the bench_smoke test) shortens the scene.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include "agents/scene/document.h"

namespace gp {
namespace {

SceneDescription crowd(int actors, int frames) {
  SceneDescription s;
  s.frames = frames;
  s.fps = 25;
  for (int i = 0; i < 20; ++i) {
    ObjectDesc o;
    o.id = "crate" + std::to_string(i);
    o.shape.box = glm::vec3(0.5f);
    o.position = glm::vec3(float(i % 5) * 3.0f - 6.0f, 0, float(i / 5) * 3.0f - 4.0f);
    o.features["interest"] = 0.05 * i;
    s.objects.push_back(o);
  }
  for (int i = 0; i < actors; ++i) {
    ActorDesc a;
    a.id = "a" + std::to_string(i);
    a.position = glm::vec3(float(i % 10) * 1.5f - 7.5f, 0, float(i / 10) * 1.5f + 8.0f);
    a.yaw = 180;
    s.actors.push_back(a);
  }
  return s;
}

void BM_UiWaitWhileRecomputing(benchmark::State& st) {
  const double budget = static_cast<double>(st.range(0)) / 1000.0;  // s per UI frame
  const bool smoke = std::getenv("GEPPETTO_BENCH_SMOKE") != nullptr;
  Document doc(crowd(100, smoke ? 40 : 250));
  const int n = doc.scene().frames;
  while (doc.framesReady() < n) doc.computeSlice(0, 1.0);
  using Clock = std::chrono::steady_clock;
  double maxWait = 0, sumWait = 0, simSeconds = 0;
  long calls = 0, frames = 0;
  int k = 0;
  for (auto _ : st) {
    // The animator drags a crate at frame 5 while looking at frame 5: frames 5.. are stale.
    doc.moveObject("crate3", 5, glm::vec3(float(k++ % 7), 0, 2), true);
    while (doc.framesReady() < n) {
      const auto t0 = Clock::now();
      const int computed = doc.computeSlice(5, budget);
      const double w = std::chrono::duration<double>(Clock::now() - t0).count();
      maxWait = std::max(maxWait, w);
      sumWait += w;
      simSeconds += w;
      frames += computed;
      ++calls;
    }
  }
  st.counters["max_wait_ms"] = maxWait * 1e3;
  st.counters["mean_wait_ms"] = calls ? sumWait / calls * 1e3 : 0;
  st.counters["frame_ms"] = frames ? simSeconds / frames * 1e3 : 0;
  st.counters["ui_frames"] = static_cast<double>(calls) / std::max<int64_t>(1, st.iterations());
}
BENCHMARK(BM_UiWaitWhileRecomputing)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace gp
