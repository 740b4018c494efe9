// World::perceivedCentre is read by peripheral vision and the attention manager instead of each
// object's comms, on the promise that nothing moves an object between the end of the World phase
// and the start of the Behaviour phase. Probes in the Perception and Attention phases check every
// object's perceived centre against its own, every frame, in shipped scenes where objects fly
// (ballistic), are carried by a hand, and actors walk. The values of objects that do not move are kept
// across frames, so the checks also run through edits of their keys and scrubs to cached frames.
#include <gtest/gtest.h>

#include <string>

#include "agents/scene/simulation.h"
#include "world/scene_file.h"

namespace gp {
namespace {

struct CentreProbe final : public Agent {
  CentreProbe(std::string n, Phase p, World& w, int* mismatches, int* checks)
      : Agent(std::move(n)), phase_(p), w_(w), mismatches_(mismatches), checks_(checks) {}
  Phase phase() const override { return phase_; }
  void advanceFrame(const FrameContext&) override {
    for (uint32_t i = 0; i < w_.size(); ++i) {
      ++*checks_;
      if (!(w_.perceivedCentre(i) == w_.object(i).centre())) ++*mismatches_;
    }
  }
  Phase phase_;
  World& w_;
  int* mismatches_;
  int* checks_;
};

void expectExact(const std::string& file, int frames) {
  Simulation sim(loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/" + file));
  int mismatches = 0, checks = 0;
  sim.timeline().add<CentreProbe>("probe.perception", Phase::Perception, sim.world(), &mismatches, &checks);
  sim.timeline().add<CentreProbe>("probe.attention", Phase::Attention, sim.world(), &mismatches, &checks);
  const int last = std::min(frames, sim.timeline().length()) - 1;
  sim.timeline().goTo(last);
  EXPECT_GT(checks, last * 2) << file;
  EXPECT_EQ(mismatches, 0) << file;
}

// A tree's only key moved, a second key given to another (it starts moving mid-scene), a scrub back
// to a cached frame and on past the edits: every perceived centre still equals the object's own.
TEST(PerceivedCentre, StaysExactThroughKeyEditsAndScrubs) {
  Simulation sim(loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/nav_forest.json"));
  int mismatches = 0, checks = 0;
  sim.timeline().add<CentreProbe>("probe.perception", Phase::Perception, sim.world(), &mismatches, &checks);
  Timeline& t = sim.timeline();
  t.goTo(80);
  PhysicalObject* a = sim.world().find("tree03");
  PhysicalObject* b = sim.world().find("tree07");
  ASSERT_TRUE(a && b);
  const glm::vec3 pa = *a->position.ptr(), pb = *b->position.ptr();
  a->position.setKey(0, pa + glm::vec3(0.4f, 0, -0.3f));
  t.goTo(60);
  b->position.setKey(40, pb);
  b->position.setKey(70, pb + glm::vec3(-1.0f, 0, 0.5f));
  t.goTo(30);
  t.goTo(120);
  t.goTo(10);
  t.goTo(90);
  EXPECT_GT(checks, 100 * static_cast<int>(sim.world().size()));
  EXPECT_EQ(mismatches, 0);
  // The edits did move them as seen.
  EXPECT_NE(sim.world().perceivedCentre(a->index()).x, pa.x);
}

TEST(PerceivedCentre, EqualsTheObjectsOwnThroughPerceptionAndAttention) {
  expectExact("nav_fielder.json", 200);      // a ball in flight, an actor running to it
  expectExact("competence_drink.json", 150);  // a can lifted by the hand
  expectExact("nav_step_over.json", 150);     // an actor walking
}

}  // namespace
}  // namespace gp
