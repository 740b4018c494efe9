// The timeline: caching, staleness and recomputation, triggers, checkpoints under a budget.
#include <gtest/gtest.h>

#include "agents/timeline.h"

namespace gp {
namespace {

// Integrates a keyed input into a continuous output and counts its calls per frame.
class Integrator final : public Agent {
 public:
  Integrator(std::string name, Comm<double>& in, Comm<double>& out) : Agent(std::move(name)), in_(in), out_(out) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& c) override {
    calls.push_back(c.frame);
    out_.set((out_.hasValue() ? out_.get() : 0.0) + *in_.ptr());
  }
  std::vector<int> calls;

 private:
  Comm<double>& in_;
  Comm<double>& out_;
};

struct Net : ::testing::Test {
  Timeline t{{.fps = 25, .length = 300}};
  Comm<double>& in = t.root().addKeyed<double>("in", 1.0);
  Comm<double>& out = t.root().addContinuous<double>("out", 0.0);
  Integrator& agent = t.add<Integrator>("integrator", in, out);
};

TEST_F(Net, FirstComputationCallsEachFrameOnce) {
  t.goTo(99);
  ASSERT_EQ(agent.calls.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(agent.calls[i], i);
  EXPECT_EQ(out.get(), 100.0);
}

TEST_F(Net, RevisitingCachedFramesCallsNoAgent) {
  t.goTo(199);
  agent.calls.clear();
  t.resetStats();
  for (int f : {0, 150, 3, 199, 77, 77, 198}) {
    t.goTo(f);
    EXPECT_EQ(out.get(), f + 1.0) << "frame " << f;
  }
  EXPECT_TRUE(agent.calls.empty());
  EXPECT_EQ(t.stats().advanceCalls, 0u);
  EXPECT_EQ(t.stats().framesComputed, 0u);
}

TEST_F(Net, EditRecomputesOnlyFromTheEditUpToTheFrameAsked) {
  t.goTo(250);
  agent.calls.clear();
  in.setKey(100, 1.0);   // same value as before, but a key at 100: stale from 100
  in.setKey(101, 3.0);   // changes frames from 101 on
  EXPECT_EQ(t.validEnd(), 100);
  t.goTo(50);  // before the edit: cached, no calls
  EXPECT_TRUE(agent.calls.empty());
  t.goTo(120);
  ASSERT_FALSE(agent.calls.empty());
  EXPECT_EQ(agent.calls.front(), 100);
  EXPECT_EQ(agent.calls.back(), 120);
  EXPECT_EQ(agent.calls.size(), 21u);  // 100..120 and nothing else
  EXPECT_EQ(out.get(), 101.0 + 20 * 3.0);
}

TEST_F(Net, ConstEditRecomputesFromTheStart) {
  auto& gain = t.root().addConst<double>("gain", 1.0);  // structural: stales all
  t.goTo(60);
  agent.calls.clear();
  gain.setConst(2.0);
  EXPECT_EQ(t.validEnd(), 0);
  t.goTo(10);
  EXPECT_EQ(agent.calls.front(), 0);
  EXPECT_EQ(agent.calls.size(), 11u);
}

// Many writers of one comm in a frame: every write reaches the subscriber, in order.
class Requester final : public Agent {
 public:
  Requester(std::string n, Comm<int>& req, int v) : Agent(std::move(n)), req_(req), v_(v) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext&) override {
    req_.set(v_);
    req_.set(v_ + 100);
  }

 private:
  Comm<int>& req_;
  int v_;
};
class Manager final : public Agent {
 public:
  Manager(Comm<int>& req) : Agent("manager"), req_(req) { req.subscribe(*this); }
  Phase phase() const override { return Phase::Attention; }
  void advanceFrame(const FrameContext&) override {}
  void paramChanged(CommBase& c) override {
    EXPECT_EQ(&c, &req_);
    got.push_back(req_.get());
  }
  std::vector<int> got;

 private:
  Comm<int>& req_;
};

TEST(Triggers, EveryWriteInAFrameIsDeliveredInOrder) {
  Timeline t({.length = 10});
  auto& req = t.root().addContinuous<int>("requests", 0);
  auto& m = t.add<Manager>(req);
  t.add<Requester>("a", req, 1);
  t.add<Requester>("b", req, 2);
  t.goTo(0);
  EXPECT_EQ(m.got, (std::vector<int>{1, 101, 2, 102}));
  m.got.clear();
  t.goTo(0);  // cached: no triggers
  EXPECT_TRUE(m.got.empty());
}

TEST(Triggers, KeyedChangesTriggerOnlyWhenTheValueChanges) {
  Timeline t({.length = 30});
  auto& k = t.root().addKeyed<int>("mode", 0);
  k.setKey(10, 1);
  struct Watch final : Agent {
    Watch(Comm<int>& c) : Agent("watch") { c.subscribe(*this); }
    Phase phase() const override { return Phase::Perception; }
    void advanceFrame(const FrameContext& f) override { frame = f.frame; }
    void paramChanged(CommBase&) override { seen.push_back(frame + 1); }
    int frame = -1;
    std::vector<int> seen;
  };
  auto& w = t.add<Watch>(k);
  t.goTo(29);
  EXPECT_EQ(w.seen, (std::vector<int>{0, 10}));  // the first value, then the change at 10
}

TEST(Checkpoints, EvictedFramesRecomputeFromTheNearestCheckpointIdentically) {
  auto build = [](Timeline& t) -> Comm<double>& {
    auto& in = t.root().addKeyed<double>("in", 1.0);
    auto& out = t.root().addContinuous<double>("out", 0.0);
    in.setKey(500, 4.0, Interp::Hermite);
    in.setKey(900, -2.0);
    t.add<Integrator>("i", in, out);
    return out;
  };
  Timeline ref({.length = 1000});
  auto& refOut = build(ref);
  std::vector<std::vector<uint8_t>> states(1000);
  for (int f = 0; f < 1000; ++f) {
    ref.goTo(f);
    states[f] = ref.captureState();
  }
  (void)refOut;
  // 40 bytes a frame would need 40 kB: give it 4 kB.
  Timeline t({.length = 1000, .cacheBudgetBytes = 4000, .checkpointInterval = 8});
  build(t);
  t.goTo(999);
  EXPECT_LE(t.cache().bytes(), 4000u);
  EXPECT_GT(t.cache().evictions(), 0u);
  uint64_t seed = 12345;
  for (int i = 0; i < 300; ++i) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    const int f = static_cast<int>((seed >> 33) % 1000);
    t.resetStats();
    t.goTo(f);
    ASSERT_EQ(t.captureState(), states[f]) << "frame " << f;
    // Recomputation starts at the checkpoint before f, never earlier than needed.
    if (t.stats().framesComputed > 0) {
      EXPECT_LE(t.stats().framesComputed, static_cast<uint64_t>(t.cache().checkpointInterval()) + 1);
    }
    EXPECT_LE(t.cache().bytes(), 4000u);
  }
}

TEST(Timeline, StepTowardsComputesInSlices) {
  Timeline t({.length = 100});
  auto& in = t.root().addKeyed<double>("in", 1.0);
  auto& out = t.root().addContinuous<double>("out", 0.0);
  t.add<Integrator>("i", in, out);
  int slices = 0;
  while (!t.stepTowards(99, 10)) ++slices;
  EXPECT_EQ(slices, 9);
  EXPECT_EQ(out.get(), 100.0);
}

}  // namespace
}  // namespace gp
