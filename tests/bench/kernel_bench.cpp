// Kernel benchmarks: a synthetic network of 1,000 agents and 10,000 comms.
//   BM_AdvanceFrame      computing one new frame (every agent's advanceFrame plus the snapshot)
//   BM_GoToCachedFrame   going to a cached frame, for 100 and 1,000 frames computed: the cost must
//                        not grow with the number of frames computed
// Counters: bytes of cache per frame.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "agents/timeline.h"

namespace gp {
namespace {

class SynthAgent final : public Agent {
 public:
  SynthAgent(std::string n, std::vector<Comm<double>*> own, std::vector<Comm<glm::vec3>*> ownVec,
             std::vector<const double*> reads)
      : Agent(std::move(n)), own_(std::move(own)), ownVec_(std::move(ownVec)), reads_(std::move(reads)) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& c) override {
    RandomStream rs = random("noise");
    double s = state_;
    for (const double* r : reads_) s += 0.1 * *r;
    s = std::tanh(s + rs.uniform(-0.5, 0.5));
    state_ = s;
    for (size_t i = 0; i < own_.size(); ++i) own_[i]->set(s * static_cast<double>(i));
    for (size_t i = 0; i < ownVec_.size(); ++i) ownVec_[i]->set(glm::vec3(static_cast<float>(s), static_cast<float>(i), static_cast<float>(c.time)));
  }
  void saveState(StateWriter& w) const override { w.pod(state_); }
  void loadState(StateReader& r) override { r.pod(state_); }
  void reset() override { state_ = 0; }

 private:
  std::vector<Comm<double>*> own_;
  std::vector<Comm<glm::vec3>*> ownVec_;
  std::vector<const double*> reads_;
  double state_ = 0;
};

std::unique_ptr<Timeline> makeNetwork(int length, int agents = 1000, int commsPerAgent = 10) {
  auto t = std::make_unique<Timeline>(TimelineConfig{.fps = 25, .length = length, .seed = 1});
  std::vector<std::vector<Comm<double>*>> owned(agents);
  std::vector<std::vector<Comm<glm::vec3>*>> ownedVec(agents);
  CommBundle& root = t->root().child("agents");
  for (int a = 0; a < agents; ++a) {
    CommBundle& b = root.child("a" + std::to_string(a));
    for (int c = 0; c < commsPerAgent; ++c) {
      if (c % 2) ownedVec[a].push_back(&b.addContinuous<glm::vec3>("v" + std::to_string(c), glm::vec3(0)));
      else owned[a].push_back(&b.addContinuous<double>("d" + std::to_string(c), 0.0));
    }
  }
  uint64_t s = 42;
  for (int a = 0; a < agents; ++a) {
    std::vector<const double*> reads;
    for (int k = 0; k < 3; ++k) {
      s = mix64(s);
      reads.push_back(owned[s % agents][0]->ptr());
    }
    t->add<SynthAgent>("agent" + std::to_string(a), owned[a], ownedVec[a], reads);
  }
  return t;
}

void BM_AdvanceFrame(benchmark::State& st) {
  const int length = 400;
  auto t = makeNetwork(length);
  int f = 0;
  for (auto _ : st) {
    if (f == length) {
      st.PauseTiming();
      t->invalidateFrom(0);
      f = 0;
      st.ResumeTiming();
    }
    t->goTo(f++);
  }
  st.counters["agents"] = 1000;
  st.counters["comms"] = 10000;
  st.counters["cache_bytes_per_frame"] = static_cast<double>(t->stats().lastBlobBytes);
  st.counters["per_agent_ns"] = benchmark::Counter(1000.0 * st.iterations(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_AdvanceFrame)->Unit(benchmark::kMicrosecond);

void BM_GoToCachedFrame(benchmark::State& st) {
  const int computed = static_cast<int>(st.range(0));
  auto t = makeNetwork(computed);
  t->goTo(computed - 1);
  uint64_t s = 7;
  for (auto _ : st) {
    s = mix64(s);
    t->goTo(static_cast<int>(s % static_cast<uint64_t>(computed)));
  }
  if (t->stats().framesComputed != static_cast<uint64_t>(computed)) st.SkipWithError("a cached frame was recomputed");
  st.counters["frames_computed"] = computed;
  st.counters["cache_MB"] = static_cast<double>(t->cache().bytes()) / 1e6;
}
BENCHMARK(BM_GoToCachedFrame)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gp
