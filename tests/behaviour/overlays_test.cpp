// Overlay data (issue 8): each overlay shows what its source says - the gaze ray runs from the eyes
// to the focus of attention (on the focused object), the aware marks are the aware list, the path
// is the walk generator's spline and the footfall its planned one, collisions are the objects the
// actor is stopping for or has just predicted a collision with.
#include <gtest/gtest.h>

#include "agents/competence/competence_agent.h"
#include "agents/navigation/navigation_agent.h"
#include "agents/scene/overlays.h"
#include "agents/scene/simulation.h"

namespace gp {
namespace {

const char* kOverlayScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 250, "seed": 9,
  "objects": [{"id": "crate", "shape": {"box": [0.8, 1.2, 0.8]}, "position": [0.2, 0, 5], "flags": ["avoid", "occluding"],
               "features": {"interest": 0.9}}],
  "actors": [{"id": "anna", "position": [0, 0, 0], "destinations": [[0, 0, 10], [3, 0, 14]],
              "requests": [{"time": 0.5, "kind": "immediate", "object": "crate", "glance": 0}]}]})";

TEST(Overlays, EachOverlayShowsItsSource) {
  Simulation sim(parseSceneText(kOverlayScene, "o.json"));
  Actor& a = *sim.findActor("anna");
  const auto& nav = dynamic_cast<const NavigationAgent&>(*sim.timeline().findAgent("navigation.anna"));
  const PhysicalObject& crate = *sim.world().find("crate");
  bool sawGazeOnCrate = false, sawPath = false, sawAware = false;
  for (int f = 0; f < 250; f += 5) {
    sim.timeline().goTo(f);
    const auto ov = overlaysAt(sim);
    ASSERT_EQ(ov.size(), 1u);
    const ActorOverlays& o = ov[0];
    ASSERT_TRUE(o.gaze);
    EXPECT_LT(glm::distance(o.eyes, *a.bundle().child("body").get<glm::vec3>("eyes").ptr()), 1e-6f);
    EXPECT_LT(glm::distance(o.focus, *a.bundle().child("gaze").get<glm::vec3>("fixation").ptr()), 1e-6f);
    if (o.focusObject == static_cast<int32_t>(crate.index())) {
      sawGazeOnCrate = true;
      // The ray ends on the object it is focused on: over the centre of its bounding box, at a
      // height inside it (the actor may keep its preferred vertical gaze angle, 4.4.4).
      const glm::vec3 c = crate.centre();
      EXPECT_LT(glm::distance(glm::vec2(o.focus.x, o.focus.z), glm::vec2(c.x, c.z)), 0.05f) << "frame " << f;
      EXPECT_GE(o.focus.y, -0.01f) << "frame " << f;
      EXPECT_LE(o.focus.y, 1.21f) << "frame " << f;
    }
    EXPECT_EQ(o.aware, *a.bundle().child("gaze").get<std::vector<int32_t>>("aware").ptr());
    if (!o.aware.empty()) sawAware = true;
    ASSERT_TRUE(o.periphery);
    EXPECT_FLOAT_EQ(o.perceptionRadius, static_cast<float>(*a.attention().get<double>("perception_radius").ptr()));
    if (nav.walker().walking()) {
      ASSERT_GT(o.path.size(), 1u);
      sawPath = true;
      const KochanekBartelsSpline& s = nav.walker().path();
      EXPECT_LT(glm::distance(glm::vec2(o.path.front().x, o.path.front().z), s.point(0)), 1e-5f);
      EXPECT_LT(glm::distance(glm::vec2(o.path.back().x, o.path.back().z), s.point(s.maxParameter())), 1e-5f);
      const glm::vec3 mid = o.path[o.path.size() / 2];
      EXPECT_LT(glm::distance(glm::vec2(mid.x, mid.z), s.point(s.maxParameter() * float(o.path.size() / 2) / float(o.path.size() - 1))), 1e-4f);
      ASSERT_EQ(o.footfalls.size(), 1u);
      EXPECT_LT(glm::distance(glm::vec2(o.footfalls[0].x, o.footfalls[0].z), nav.walker().plannedFootfall().p), 1e-6f);
    } else {
      EXPECT_TRUE(o.path.empty());
    }
    for (int32_t c : o.collisions) EXPECT_EQ(c, static_cast<int32_t>(crate.index())) << "only the crate is in the way";
  }
  EXPECT_TRUE(sawGazeOnCrate) << "the immediate request puts the focus on the crate";
  EXPECT_TRUE(sawPath);
  EXPECT_TRUE(sawAware);
}

// The contact overlay shows where the running competence's contact arguments are: nothing before it
// starts, then the can (wherever the hand has taken it) and the friend.
TEST(Overlays, ContactsAreTheRunningCompetencesArguments) {
  Simulation sim(loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/competence_drink.json"));
  const PhysicalObject& can = *sim.world().find("can1");
  const PhysicalObject& bob = sim.findActor("bob")->body();
  const auto& comp = dynamic_cast<const CompetenceAgent&>(*sim.timeline().findAgent("competence.anna"));
  sim.timeline().goTo(0);
  ASSERT_EQ(overlaysAt(sim)[0].actor, "anna");
  EXPECT_TRUE(overlaysAt(sim)[0].contacts.empty()) << "no competence runs at frame 0";
  int running = 0;
  float canTravel = 0;
  glm::vec3 first{0.0f};
  for (int f = 0; f < sim.timeline().length(); f += 3) {
    sim.timeline().goTo(f);
    const ActorOverlays o = overlaysAt(sim)[0];
    if (comp.status().ptr()->phase != CompetenceStatus::Running) continue;
    ASSERT_EQ(o.contacts.size(), 2u) << "frame " << f;
    EXPECT_LT(glm::distance(o.contacts[0], *can.position.ptr()), 1e-5f) << "frame " << f;
    EXPECT_LT(glm::distance(o.contacts[1], *bob.position.ptr()), 1e-5f) << "frame " << f;
    if (running++ == 0) first = o.contacts[0];
    canTravel = std::max(canTravel, glm::distance(first, o.contacts[0]));
  }
  EXPECT_GT(running, 10);
  EXPECT_GT(canTravel, 0.1f) << "the can's contact moves with the can as the hand lifts it";
}

}  // namespace
}  // namespace gp
