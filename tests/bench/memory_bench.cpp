// Bounded memory at scale (issue 10): a 1,000-actor scene of 50,000 frames (33 minutes at 25 fps)
// computed from the first frame to the last within a 2 GB frame cache budget, then a scrub back to
// evicted frames. Counters: peak cache bytes, the checkpoint interval the cache ended with, frames
// still cached, evictions, and the time of a jump to an evicted frame.
// GEPPETTO_BENCH_SMOKE=1 (the bench_smoke test) runs 100 actors over 500 frames under 64 MB
// instead (still over budget, so eviction and recomputation run). GEPPETTO_BENCH_FRAMES=N shortens
// the full-size run to N frames (to measure its rate and memory trend in minutes, not an hour).
// The process's resident memory is reported too: the budget bounds the cache, and the allocator's
// overhead on top of it is what the machine actually pays.
#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "agents/scene/simulation.h"

namespace gp {
namespace {

bool smoke() {
  const char* s = std::getenv("GEPPETTO_BENCH_SMOKE");
  return s && *s && std::string(s) != "0";
}

// Resident memory now, in MB (from /proc/self/statm), and the peak so far (getrusage).
double rssMB() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
}
double peakRssMB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

SceneDescription crowd(int actors, int frames) {
  SceneDescription s;
  s.fps = 25;
  s.frames = frames;
  for (int a = 0; a < actors; ++a) {
    ActorDesc d;
    d.id = "actor" + std::to_string(a);
    d.position = {static_cast<float>(a % 40) * 2.5f, 0.0f, static_cast<float>(a / 40) * 2.5f};
    s.actors.push_back(d);
  }
  return s;
}

void BM_LongCrowdUnderBudget(benchmark::State& state) {
  const bool small = smoke();
  const int actors = small ? 100 : 1000;
  const char* framesEnv = std::getenv("GEPPETTO_BENCH_FRAMES");
  const int frames = framesEnv && std::atoi(framesEnv) > 0 ? std::atoi(framesEnv) : small ? 500 : 50'000;
  const size_t budget = small ? size_t{64} << 20 : size_t{2} << 30;
  const SceneDescription scene = crowd(actors, frames);
  for (auto _ : state) {
    state.PauseTiming();
    SimulationOptions opts;
    opts.cacheBudgetBytes = budget;
    Simulation sim(scene, opts);
    // Keyed paths: each actor walks a square of its own size, a key every 5 s.
    for (size_t a = 0; a < sim.actors().size(); ++a) {
      PhysicalObject& body = sim.actors()[a]->body();
      const glm::vec3 start = *body.position.ptr();
      const float r = 1.0f + static_cast<float>(a % 4);
      const glm::vec3 corner[4] = {{0, 0, 0}, {r, 0, 0}, {r, 0, r}, {0, 0, r}};
      for (int k = 0, f = 0; f < frames; ++k, f += 125) body.position.setKey(f, start + corner[(k + a) % 4]);
    }
    state.ResumeTiming();
    Timeline& tl = sim.timeline();
    const double rssBefore = rssMB(), cpu0 = bench::processCpu();
    size_t peak = 0;
    for (int f = 0; f < frames; f += 250) {  // in slices, as the GUI computes, sampling the peak
      while (!tl.stepTowards(std::min(frames - 1, f + 249), 250)) peak = std::max(peak, tl.cache().bytes());
      peak = std::max(peak, tl.cache().bytes());
    }
    const double computeCpu = bench::processCpu() - cpu0, rssAfterCompute = rssMB();
    const auto t0 = std::chrono::steady_clock::now();
    int evictedVisits = 0;
    for (int f = 1; f < frames; f += frames / 20 + 1)
      if (!tl.cached(f)) {
        tl.goTo(f);
        ++evictedVisits;
        peak = std::max(peak, tl.cache().bytes());
      }
    const double jumpSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.counters["actors"] = actors;
    state.counters["frames"] = frames;
    state.counters["peak_cache_MB"] = static_cast<double>(peak) / (1 << 20);
    state.counters["budget_MB"] = static_cast<double>(budget) / (1 << 20);
    state.counters["blob_bytes"] = static_cast<double>(tl.stats().lastBlobBytes);
    state.counters["checkpoint_interval"] = tl.cache().checkpointInterval();
    state.counters["frames_cached"] = static_cast<double>(tl.cache().framesCached());
    state.counters["evictions"] = static_cast<double>(tl.cache().evictions());
    state.counters["evicted_jump_ms"] = evictedVisits ? 1000 * jumpSeconds / evictedVisits : 0.0;
    state.counters["us_per_actor_frame_cpu"] = 1e6 * computeCpu / (static_cast<double>(actors) * frames);
    state.counters["rss_scene_MB"] = rssBefore;          // the scene built, nothing computed
    state.counters["rss_computed_MB"] = rssAfterCompute;  // after the last frame
    state.counters["rss_peak_MB"] = peakRssMB();
    if (peak > budget) state.SkipWithError("the cache went over its budget");
  }
}
BENCHMARK(BM_LongCrowdUnderBudget)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace gp
