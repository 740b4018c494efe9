// Two walkers stopped for each other (issue 11, SteerSuite's crossing-3): each stops for the other
// side-on, and "start again when it has passed" could never fire for either - both stood to the
// end. The one nearer the crossing of their facing lines goes first (a tie to the lower object
// index), the other waits for it to pass and follows.
#include <gtest/gtest.h>

#include "agents/navigation/obstacle_avoidance.h"
#include "navigation_test_util.h"

namespace gp {
namespace {

TEST(NavigationPriority, TheWalkerNearerTheCrossingGoesFirst) {
  // Ann at (3, 0) facing -x, Bob at (0, -4) facing +z: they cross at the origin, Ann 3 m from it.
  const glm::vec2 ann(3, 0), annF(-1, 0), bob(0, -4), bobF(0, 1);
  EXPECT_TRUE(goesFirst(ann, annF, bob, bobF, false));
  EXPECT_FALSE(goesFirst(bob, bobF, ann, annF, true));
  // Exactly one of the two goes whatever the tie-break, unless it is a tie.
  const glm::vec2 bob2(0, -3.05f);
  EXPECT_TRUE(goesFirst(ann, annF, bob2, bobF, true));
  EXPECT_FALSE(goesFirst(ann, annF, bob2, bobF, false));
  EXPECT_TRUE(goesFirst(bob2, bobF, ann, annF, true));
  // Facing lines that cross behind one of them, or (nearly) parallel ones: no crossing to wait at.
  EXPECT_TRUE(goesFirst(ann, annF, glm::vec2(0, 2), bobF, false));      // behind Bob
  EXPECT_TRUE(goesFirst(ann, annF, glm::vec2(-2, 1), glm::vec2(-1, 0.1f), false));  // both facing -x
}

struct Crossing {
  std::vector<navtest::EventAt> stops, resumes, arrivals;
  int bumps = 0;
};

// Ann walks from (d, 0) along -x to (-10, 0), Bob from (0, -d k) along +z to (0, 10): on a
// collision course at right angles, both seeing the other side-on.
Crossing cross(float d, float k) {
  SceneDescription s;
  s.fps = 20;
  s.frames = 600;
  s.seed = 1;
  ActorDesc ann;
  ann.id = "ann";
  ann.position = {d, 0, 0};
  ann.yaw = -90;
  ann.destinations = {{-10, 0, 0}};
  ActorDesc bob;
  bob.id = "bob";
  bob.position = {0, 0, -d * k};
  bob.yaw = 0;
  bob.destinations = {{0, 0, 10}};
  s.actors = {ann, bob};
  s.sourcePath = GEPPETTO_SOURCE_DIR;  // motions/walk.bvh
  Simulation sim(s);
  const auto recs = navtest::run(sim);
  Crossing c;
  c.stops = navtest::events(recs, "stop_for");
  c.resumes = navtest::events(recs, "resume");
  c.arrivals = navtest::events(recs, "arrived");
  c.bumps = navtest::bumps(recs);
  return c;
}

void expectOrder(const Crossing& c, const std::string& first, const std::string& second) {
  // Both stopped for the other (the case the rule is for), then the one with priority resumed
  // first, the other after it; both arrived, and nobody bumped.
  ASSERT_EQ(c.stops.size(), 2u);
  EXPECT_NE(c.stops[0].event["actor"], c.stops[1].event["actor"]);
  ASSERT_EQ(c.resumes.size(), 2u);
  EXPECT_EQ(c.resumes[0].event["actor"], first);
  EXPECT_EQ(c.resumes[1].event["actor"], second);
  EXPECT_GT(c.resumes[1].frame, c.resumes[0].frame + 10) << "the second waits for the first to pass";
  ASSERT_EQ(c.arrivals.size(), 2u);
  EXPECT_EQ(c.arrivals[0].event["actor"], first);
  EXPECT_EQ(c.bumps, 0);
}

TEST(NavigationPriority, TwoWalkersStoppedForEachOtherBothGoOnNearerFirst) {
  // The same distance from the crossing: a tie, Ann (the lower object index) first. The stopped
  // pair stood to the end before (neither ever saw the other pass).
  expectOrder(cross(6.0f, 1.0f), "ann", "bob");
  // Bob nearer: Bob first; Ann nearer: Ann first.
  expectOrder(cross(6.0f, 0.9f), "bob", "ann");
  expectOrder(cross(6.0f, 1.1f), "ann", "bob");
}

}  // namespace
}  // namespace gp
