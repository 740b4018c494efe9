// Property test: after any sequence of edits and scrubs, every frame is bit-identical to a fresh
// run with the same final keys. The network's agents draw random numbers, keep private state,
// trigger each other and drive keyed comms, so any state the cache failed to restore shows up.
#include <gtest/gtest.h>

#include <memory>

#include "agents/timeline.h"

namespace gp {
namespace {

constexpr int kLength = 40;

// A small deterministic generator for building networks and edit scripts.
struct Dice {
  uint64_t s;
  uint64_t next() { return s = mix64(s); }
  int below(int n) { return static_cast<int>(next() % static_cast<uint64_t>(n)); }
  double uniform() { return unitDouble(next()); }
};

class RandomAgent final : public Agent {
 public:
  RandomAgent(std::string name, Phase phase, std::vector<Comm<double>*> inputs, Comm<double>& out,
              Comm<double>* watched, Comm<glm::vec3>* drivable, bool forgetful)
      : Agent(std::move(name)), phase_(phase), inputs_(std::move(inputs)), out_(out), drivable_(drivable),
        forgetful_(forgetful) {
    if (watched) watched->subscribe(*this);
  }
  Phase phase() const override { return phase_; }
  void reset() override {
    history_.clear();
    triggers_ = 0;
    hidden_ = 0;
  }
  void advanceFrame(const FrameContext& c) override {
    RandomStream rs = random("noise");
    double v = 0.0;
    for (Comm<double>* in : inputs_) v += in->hasValue() ? *in->ptr() : 0.0;
    v = 0.5 * v + rs.normal(0.0, 1.0) + 0.01 * triggers_;
    if (rs.chance(0.3)) history_.push_back(v);
    if (history_.size() > 5) history_.erase(history_.begin());
    for (double h : history_) v += 0.1 * h;
    if (forgetful_) v += ++hidden_;  // private state that is not snapshotted: a deliberate bug
    out_.set(std::tanh(v / 10.0) * 10.0);
    if (drivable_) {
      const int phase = c.frame % 13;
      if (phase == 4) drivable_->hold(index());
      if (drivable_->heldBy(index())) drivable_->set(glm::vec3(static_cast<float>(v), 0, static_cast<float>(c.frame)));
      if (phase == 9) drivable_->release();
    }
  }
  void paramChanged(CommBase&) override { ++triggers_; }
  void saveState(StateWriter& w) const override {
    saveValue(w, history_);
    w.pod(triggers_);
  }
  void loadState(StateReader& r) override {
    loadValue(r, history_);
    r.pod(triggers_);
  }

 private:
  Phase phase_;
  std::vector<Comm<double>*> inputs_;
  Comm<double>& out_;
  Comm<glm::vec3>* drivable_;
  bool forgetful_;
  std::vector<double> history_;
  int64_t triggers_ = 0;
  int64_t hidden_ = 0;
};

struct Network {
  std::unique_ptr<Timeline> t;
  std::vector<Comm<double>*> keyed, consts, outs;
  std::vector<Comm<glm::vec3>*> drivables;
};

// The same structure for the same structure seed; `forgetful` plants the bug in one agent.
Network build(uint64_t structureSeed, uint64_t sceneSeed, bool forgetful = false) {
  Dice d{structureSeed};
  Network n;
  n.t = std::make_unique<Timeline>(TimelineConfig{.fps = 25, .length = kLength, .seed = sceneSeed,
                                                  .cacheBudgetBytes = 0, .checkpointInterval = 4});
  CommBundle& in = n.t->root().child("in");
  for (int i = 0; i < 4; ++i) n.keyed.push_back(&in.addKeyed<double>("k" + std::to_string(i), d.uniform()));
  for (int i = 0; i < 2; ++i) n.consts.push_back(&in.addConst<double>("c" + std::to_string(i), d.uniform()));
  for (int i = 0; i < 2; ++i) n.drivables.push_back(&in.addKeyed<glm::vec3>("p" + std::to_string(i), glm::vec3(0)));
  const int agents = 6 + d.below(6);
  CommBundle& outs = n.t->root().child("out");
  for (int i = 0; i < agents; ++i) n.outs.push_back(&outs.addContinuous<double>("o" + std::to_string(i), 0.0));
  std::vector<Comm<double>*> pool = n.keyed;
  pool.insert(pool.end(), n.consts.begin(), n.consts.end());
  pool.insert(pool.end(), n.outs.begin(), n.outs.end());
  for (int i = 0; i < agents; ++i) {
    std::vector<Comm<double>*> inputs;
    for (int k = 0; k < 1 + d.below(3); ++k) inputs.push_back(pool[d.below(static_cast<int>(pool.size()))]);
    const Phase ph = static_cast<Phase>(1 + d.below(4));
    Comm<double>* watched = d.below(2) ? n.outs[d.below(agents)] : nullptr;
    Comm<glm::vec3>* drv = i < 2 ? n.drivables[i] : nullptr;
    n.t->add<RandomAgent>("agent" + std::to_string(i), ph, inputs, *n.outs[i], watched, drv, forgetful && i == 0);
  }
  return n;
}

// Applies a random edit (or a scrub) to the network.
void randomEdit(Network& n, Dice& d) {
  const int op = d.below(7);
  if (op <= 1) {
    auto* c = n.keyed[d.below(static_cast<int>(n.keyed.size()))];
    c->setKey(d.below(kLength), d.uniform() * 4 - 2, static_cast<Interp>(d.below(3)));
  } else if (op == 2) {
    auto* c = n.keyed[d.below(static_cast<int>(n.keyed.size()))];
    if (c->keys().size() > 1) c->removeKey(c->keys().keys()[1 + d.below(static_cast<int>(c->keys().size()) - 1)].frame);
  } else if (op == 3) {
    auto* c = n.keyed[d.below(static_cast<int>(n.keyed.size()))];
    const auto& ks = c->keys().keys();
    c->moveKey(ks[d.below(static_cast<int>(ks.size()))].frame, d.below(kLength));
  } else if (op == 4) {
    n.consts[d.below(static_cast<int>(n.consts.size()))]->setConst(d.uniform());
  } else if (op == 5) {
    n.drivables[d.below(2)]->setKey(d.below(kLength), glm::vec3(d.uniform(), 1, 2));
  } else {
    n.t->setCacheBudget(d.below(2) ? 0 : 2000);  // sometimes force evictions and replays
  }
  n.t->goTo(d.below(kLength));  // scrub somewhere
}

// Copies the edited network's final keys and consts into a fresh one and runs it from frame 0.
std::vector<std::vector<uint8_t>> freshRun(const Network& edited, uint64_t structureSeed, uint64_t sceneSeed) {
  Network f = build(structureSeed, sceneSeed);
  for (size_t i = 0; i < f.keyed.size(); ++i) {
    f.keyed[i]->removeKey(0);
    for (const auto& k : edited.keyed[i]->keys().keys()) f.keyed[i]->setKey(k.frame, k.value, k.interp);
  }
  for (size_t i = 0; i < f.drivables.size(); ++i)
    for (const auto& k : edited.drivables[i]->keys().keys()) f.drivables[i]->setKey(k.frame, k.value, k.interp);
  for (size_t i = 0; i < f.consts.size(); ++i) f.consts[i]->setConst(edited.consts[i]->get());
  std::vector<std::vector<uint8_t>> states;
  for (int fr = 0; fr < kLength; ++fr) {
    f.t->goTo(fr);
    states.push_back(f.t->captureState());
  }
  return states;
}

// Runs one random sequence; returns the first frame that differs from a fresh run, or -1.
int firstMismatch(uint64_t caseSeed, bool forgetful) {
  const uint64_t structure = mix64(caseSeed), scene = caseSeed % 1000;
  Network n = build(structure, scene, forgetful);
  Dice d{caseSeed ^ 0xabcdef};
  n.t->goTo(kLength - 1);
  const int edits = 3 + d.below(10);
  for (int e = 0; e < edits; ++e) randomEdit(n, d);
  const auto expected = freshRun(n, structure, scene);
  // Visit the frames in a scrambled order, as an animator scrubbing would.
  for (int i = 0; i < kLength; ++i) {
    const int fr = (i * 17 + static_cast<int>(caseSeed % kLength)) % kLength;
    n.t->goTo(fr);
    if (n.t->captureState() != expected[fr]) return fr;
  }
  return -1;
}

TEST(DeterminismProperty, RandomEditSequencesMatchAFreshRunBitForBit) {
  for (uint64_t c = 1; c <= 200; ++c) ASSERT_EQ(firstMismatch(c, false), -1) << "case " << c;
}

// The framework notices: an agent with state it does not snapshot must break the property.
TEST(DeterminismProperty, AnAgentThatHidesStateIsCaught) {
  int caught = 0;
  for (uint64_t c = 1; c <= 20; ++c) caught += firstMismatch(c, true) >= 0;
  EXPECT_GE(caught, 18);
}

TEST(DeterminismProperty, TheSeedChangesTheAnimationAndNothingElseDoes) {
  auto run = [](uint64_t seed) {
    Network n = build(77, seed);
    n.t->goTo(kLength - 1);
    return n.t->captureState();
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

}  // namespace
}  // namespace gp
