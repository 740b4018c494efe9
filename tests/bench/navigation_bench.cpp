// Navigation benchmark (issue 6): navigation with attention per actor and frame, for 1, 100 and
// 1,000 actors walking through a forest and along streets, with attention gating on and off side by
// side. Counted: the Perception, Attention and Behaviour phases (peripheral vision, the attention
// manager, the navigation agent with its walk generator and reactive hierarchy) - from a probe
// after the world's agents to a probe after the last navigation agent. The mannequin (Motion) and
// the frame snapshot are reported separately as the whole frame's time.
// Counters: us_per_actor_frame (navigation with attention), us_per_actor_frame_total (whole frame),
// wall time; the same with _cpu, this thread's CPU time (what to compare on a loaded machine);
// us_per_actor_frame_keep_cpu, the part of the whole frame after the last agent (the snapshot and
// storing it in the cache).
// us_per_actor_frame_kernel, the part of the whole frame spent in the kernel (first touches of fresh
// memory), and faults_per_frame.
// Worlds keep the same density whatever the number of actors (the world grows with them).
// GEPPETTO_BENCH_SMOKE=1 runs only the small sizes for a few frames.
#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>

#include "agents/random.h"
#include "agents/scene/simulation.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;

using bench::threadCpu;

struct Mark {
  Clock::time_point wall;
  double cpu = 0;
};

struct Probe final : public Agent {
  Probe(std::string n, Phase p, Mark* mark) : Agent(std::move(n)), phase_(p), mark_(mark) {}
  Phase phase() const override { return phase_; }
  void advanceFrame(const FrameContext&) override {
    mark_->wall = Clock::now();
    mark_->cpu = threadCpu();
  }
  Phase phase_;
  Mark* mark_;
};

bool smoke() { return std::getenv("GEPPETTO_BENCH_SMOKE") != nullptr; }

// A deterministic jitter in [-0.5, 0.5) for item i (no rand: the kernel's mixer).
float jitter(uint64_t i, uint64_t k) { return static_cast<float>(unitDouble(mix64(i * 7919 + k))) - 0.5f; }

ActorDesc walker(const std::string& id, glm::vec3 from, double yaw, glm::vec3 to, bool gating) {
  ActorDesc a;
  a.id = id;
  a.position = from;
  a.yaw = yaw;
  a.destinations = {to};
  a.walking = {{"attention_gating", gating}};
  a.attention = {{"perception_radius", 15.0}};
  return a;
}

// Trees (one per 16 m^2) over a square that grows with the actors. Spread (the forest rows): the
// actors start on an 8 m lattice through the forest (one per 64 m^2 whatever their number, each
// midway between tree rows and columns) and walk north out of it. Edge (the layout measured before,
// kept as its own row): all of them in three rows along the south edge, side / N apart - 0.26 m at
// 1,000 actors, so their density grows with N and every actor sees a crowd of hundreds.
SceneDescription forestAt(int actors, bool gating, int frames, bool spread) {
  SceneDescription s;
  s.frames = frames;
  s.seed = 1;
  const int cols = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(actors)))));
  const float side = std::max(24.0f, 4.0f * static_cast<float>(cols) * 2.0f);
  const int perRow = static_cast<int>(side / 4.0f);
  for (int i = 0; i < perRow * perRow; ++i) {
    ObjectDesc t;
    t.id = "tree" + std::to_string(i);
    t.shape.kind = ShapeDesc::Cylinder;
    t.shape.radius = 0.25;
    t.shape.height = 4.0;
    t.position = glm::vec3(4.0f * (static_cast<float>(i % perRow) + 0.5f + 0.6f * jitter(i, 1)), 0,
                           4.0f * (static_cast<float>(i / perRow) + 0.5f + 0.6f * jitter(i, 2)) + 2.0f);
    t.flags = {"avoid", "occluding"};
    t.features = {{"interest", 0.2}};
    s.objects.push_back(t);
  }
  for (int a = 0; a < actors; ++a) {
    float x = side * (static_cast<float>(a) + 0.5f) / static_cast<float>(actors);
    float z0 = -2.0f - 3.0f * static_cast<float>(a % 3);
    if (spread && actors > 1) {
      x = 8.0f * static_cast<float>(a % cols) + 4.0f;
      z0 = 8.0f * static_cast<float>(a / cols) + 2.0f;
    }
    s.actors.push_back(walker("a" + std::to_string(a), glm::vec3(x, 0, z0), 0, glm::vec3(x, 0, side + 4.0f), gating));
  }
  return s;
}
SceneDescription forest(int actors, bool gating, int frames) { return forestAt(actors, gating, frames, true); }
SceneDescription forestEdge(int actors, bool gating, int frames) { return forestAt(actors, gating, frames, false); }

// Streets 60 m long and 8 m wide side by side, 20 actors on each (10 each way), a bin or a post
// every 6 m alternately on either side of the middle.
SceneDescription streets(int actors, bool gating, int frames) {
  SceneDescription s;
  s.frames = frames;
  s.seed = 1;
  const int nStreets = std::max(1, (actors + 19) / 20);
  int made = 0;
  for (int st = 0; st < nStreets; ++st) {
    const float cx = 12.0f * static_cast<float>(st);
    for (int k = 0; k < 10; ++k) {
      ObjectDesc o;
      o.id = "s" + std::to_string(st) + "_f" + std::to_string(k);
      if (k % 2) {
        o.shape.kind = ShapeDesc::Cylinder;
        o.shape.radius = 0.3;
        o.shape.height = 0.9;
      } else {
        o.shape.box = glm::vec3(0.5f, 1.3f, 0.5f);
      }
      o.position = glm::vec3(cx + (k % 2 ? 1.2f : -1.4f), 0, 6.0f * static_cast<float>(k) + 3.0f);
      o.flags = {"avoid", "occluding"};
      o.features = {{"interest", 0.4}};
      s.objects.push_back(o);
    }
    for (int k = 0; k < 20 && made < actors; ++k, ++made) {
      const bool north = k % 2 == 0;
      const float lane = cx + (north ? -0.6f : 0.6f) + 0.8f * jitter(static_cast<uint64_t>(made), 3);
      const float z = north ? -2.0f - 3.0f * static_cast<float>(k / 2) : 62.0f + 3.0f * static_cast<float>(k / 2);
      s.actors.push_back(walker("a" + std::to_string(made), glm::vec3(lane, 0, z), north ? 0 : 180,
                                glm::vec3(lane, 0, north ? 64.0f : -4.0f), gating));
    }
  }
  return s;
}

void run(benchmark::State& state, SceneDescription (*make)(int, bool, int)) {
  const int actors = static_cast<int>(state.range(0));
  const bool gating = state.range(1) != 0;
  const int warm = smoke() ? 2 : 25, measured = smoke() ? 5 : 40;
  Simulation sim(make(actors, gating, warm + measured + 1));
  Mark start, end, agentsDone;
  sim.timeline().add<Probe>("probe_start", Phase::World, &start);
  sim.timeline().add<Probe>("probe_end", Phase::Behaviour, &end);
  sim.timeline().add<Probe>("probe_agents_done", Phase::Record, &agentsDone);  // added last: runs last
  for (int f = 0; f < warm; ++f) sim.timeline().goTo(f);
  double nav = 0, total = 0, navCpu = 0, totalCpu = 0, keepCpu = 0;
  const bench::KernelUse kernel0 = bench::threadKernelUse();
  int64_t frames = 0;
  int f = warm;
  for (auto _ : state) {
    if (f >= warm + measured) {
      state.SkipWithError("out of frames");
      break;
    }
    const auto t0 = Clock::now();
    const double c0 = threadCpu();
    sim.timeline().goTo(f++);
    const double c1 = threadCpu();
    const auto t1 = Clock::now();
    const double s = std::chrono::duration<double>(end.wall - start.wall).count();
    nav += s;
    total += std::chrono::duration<double>(t1 - t0).count();
    navCpu += end.cpu - start.cpu;
    totalCpu += c1 - c0;
    keepCpu += c1 - agentsDone.cpu;
    ++frames;
    state.SetIterationTime(s);
  }
  const bench::KernelUse kernel1 = bench::threadKernelUse();
  // The whole frame's kernel part (rusage counts in ticks of the scheduler, so over all frames).
  state.counters["us_per_actor_frame_kernel"] =
      frames ? 1e6 * (kernel1.systemSeconds - kernel0.systemSeconds) / static_cast<double>(frames * actors) : 0;
  state.counters["faults_per_frame"] = frames ? (kernel1.faults - kernel0.faults) / static_cast<double>(frames) : 0;
  state.counters["us_per_actor_frame"] = frames ? 1e6 * nav / static_cast<double>(frames * actors) : 0;
  state.counters["us_per_actor_frame_total"] = frames ? 1e6 * total / static_cast<double>(frames * actors) : 0;
  state.counters["us_per_actor_frame_cpu"] = frames ? 1e6 * navCpu / static_cast<double>(frames * actors) : 0;
  state.counters["us_per_actor_frame_total_cpu"] = frames ? 1e6 * totalCpu / static_cast<double>(frames * actors) : 0;
  state.counters["us_per_actor_frame_keep_cpu"] = frames ? 1e6 * keepCpu / static_cast<double>(frames * actors) : 0;
  const auto& cache = sim.timeline().cache();
  const double actorFrames = static_cast<double>(cache.framesCached()) * actors;
  state.counters["cache_bytes_per_actor_frame"] = actorFrames > 0 ? static_cast<double>(cache.bytes()) / actorFrames : 0;
  state.counters["raw_bytes_per_actor_frame"] = actorFrames > 0 ? static_cast<double>(cache.rawBytes()) / actorFrames : 0;
  state.counters["actors"] = actors;
  state.counters["gating"] = gating ? 1 : 0;
}

void BM_NavigationForest(benchmark::State& state) { run(state, forest); }
void BM_NavigationStreet(benchmark::State& state) { run(state, streets); }
void BM_NavigationForestEdge(benchmark::State& state) { run(state, forestEdge); }

// The frame snapshot alone (every stateful comm's and agent's state written out, as the cache
// stores it each frame), on the street of 1,000 actors after 25 frames: the part of "keep" that
// does not depend on the kernel's page handling, so variants of the snapshot compare cleanly.
void BM_NavigationSnapshot(benchmark::State& state) {
  const int actors = static_cast<int>(state.range(0));
  Simulation sim(streets(actors, true, 27));
  sim.timeline().goTo(smoke() ? 2 : 25);
  size_t bytes = 0;
  for (auto _ : state) {
    const auto blob = sim.timeline().captureState();
    bytes = blob.size();
    benchmark::DoNotOptimize(blob.data());
  }
  state.counters["bytes_per_actor"] = static_cast<double>(bytes) / actors;
  state.counters["us_per_actor"] = benchmark::Counter(static_cast<double>(actors), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NavigationSnapshot)->Arg(smoke() ? 100 : 1000)->Unit(benchmark::kMicrosecond);

// One iteration per measured frame.
BENCHMARK(BM_NavigationForest)->Apply([](benchmark::internal::Benchmark* b) {
  for (int n : smoke() ? std::vector<int>{1, 100} : std::vector<int>{1, 100, 1000})
    for (int g : {1, 0}) b->Args({n, g});
})->Iterations(smoke() ? 5 : 40)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NavigationStreet)->Apply([](benchmark::internal::Benchmark* b) {
  for (int n : smoke() ? std::vector<int>{1, 100} : std::vector<int>{1, 100, 1000})
    for (int g : {1, 0}) b->Args({n, g});
})->Iterations(smoke() ? 5 : 40)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NavigationForestEdge)->Apply([](benchmark::internal::Benchmark* b) {
  for (int n : smoke() ? std::vector<int>{100} : std::vector<int>{100, 1000}) b->Args({n, 1});
})->Iterations(smoke() ? 5 : 40)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gp
