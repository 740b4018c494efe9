// Attention benchmark: the perception and attention phases (scene requests, peripheral vision,
// the attention manager) per actor and frame, in worlds of 100, 1,000 and 10,000 objects at the
// same density (one object per 9 m^2; the world grows), four actors walking through the middle.
// Only the time between the end of Phase::World and the start of Phase::Behaviour is counted (two
// probe agents), so the world's own agents and the frame snapshot are left out.
// Counters: us_per_actor_frame (wall time), us_per_actor_frame_cpu (this thread's CPU time, the one
// to compare on a loaded machine).
#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <memory>

#include "agents/attention/attention_manager.h"
#include "world/mesh.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;

using bench::threadCpu;

struct Probe final : public Agent {
  Probe(std::string n, Phase p, Clock::time_point* mark, double* cpu) : Agent(std::move(n)), phase_(p), mark_(mark), cpu_(cpu) {}
  Phase phase() const override { return phase_; }
  void advanceFrame(const FrameContext&) override {
    *mark_ = Clock::now();
    *cpu_ = threadCpu();
  }
  Phase phase_;
  Clock::time_point* mark_;
  double* cpu_;
};

struct Bench {
  std::unique_ptr<Timeline> t;
  std::unique_ptr<World> w;
  std::unique_ptr<EventLog> log;
  std::vector<std::unique_ptr<Actor>> actors;
  Clock::time_point start, end;
  double startCpu = 0, endCpu = 0;
  static constexpr int kActors = 4;
  static constexpr int kLength = 500;

  explicit Bench(int n) {
    t = std::make_unique<Timeline>(TimelineConfig{.fps = 25, .length = kLength, .seed = 1, .cacheBudgetBytes = 256u << 20});
    w = std::make_unique<World>(*t);
    log = std::make_unique<EventLog>(t->root());
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    const float spacing = 3.0f, half = 0.5f * spacing * side;
    MeshPtr box = makeBox(glm::vec3(0.5f, 1.0f, 0.5f));
    for (int i = 0; i < n; ++i) {
      const bool occ = i % 10 == 0;
      PhysicalObject& o = w->addObject("o" + std::to_string(i), box, ObjectFlags{.occluding = occ});
      o.position.setKey(0, glm::vec3(-half + spacing * (i % side) + 1.1f, 0, -half + spacing * (i / side) + 1.3f));
      o.setFeature("interest", (i % 7) / 7.0);
    }
    CommBundle& ab = t->root().child("actors");
    for (int a = 0; a < kActors; ++a) {
      ActorDesc d;
      d.id = "actor" + std::to_string(a);
      d.attention = {{"perception_radius", 10.0}, {"glance_length_mean", 0.3}, {"gaze_length_mean", 0.6}};
      PhysicalObject& body = w->addObject(d.id, makeCylinder(kBodyRadius, kBodyHeight, 12), ObjectFlags{.person = true, .moving = true});
      const glm::vec3 from(-6.0f + 4.0f * a, 0, -10), to(-6.0f + 4.0f * a, 0, -10 + 1.4f * kLength / 25.0f);
      body.position.setKey(0, from);
      body.position.setKey(kLength - 1, to);
      body.orientation.setKey(0, glm::quat(1, 0, 0, 0));
      actors.push_back(std::make_unique<Actor>(ab.child(d.id), body, d));
    }
    w->addAgents();
    t->add<Probe>("probe_start", Phase::World, &start, &startCpu);
    for (size_t a = 0; a < actors.size(); ++a) addAttentionAgents(*t, *actors[a], *w, *log, ActorDesc{});
    t->add<Probe>("probe_end", Phase::Behaviour, &end, &endCpu);
  }
};

void BM_AttentionPerActorFrame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Bench b(n);
  int f = 0;
  double total = 0, totalCpu = 0;
  int64_t frames = 0;
  b.t->goTo(0);
  for (auto _ : state) {
    if (++f >= Bench::kLength) {
      state.PauseTiming();
      b.t->invalidateFrom(0);
      b.t->goTo(0);
      f = 1;
      state.ResumeTiming();
    }
    b.t->goTo(f);
    const double s = std::chrono::duration<double>(b.end - b.start).count();
    total += s;
    totalCpu += b.endCpu - b.startCpu;
    ++frames;
    state.SetIterationTime(s);
  }
  state.counters["us_per_actor_frame"] = frames ? 1e6 * total / (frames * Bench::kActors) : 0;
  state.counters["us_per_actor_frame_cpu"] = frames ? 1e6 * totalCpu / (frames * Bench::kActors) : 0;
  state.counters["objects"] = n;
}
BENCHMARK(BM_AttentionPerActorFrame)->Arg(100)->Arg(1000)->Arg(10000)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gp
