// The navigation agent wired into the scene: an actor walks through its destinations on the walk
// generator, drives its body object and state, publishes the walk comms and pose layer, obeys walk
// requests, and its whole state is in the snapshots (scrubbing and recomputing are bit-identical).
#include <gtest/gtest.h>

#include "agents/navigation/navigation_agent.h"
#include "agents/timeline.h"
#include "determinism_test_util.h"
#include "navigation_test_util.h"

namespace gp {
namespace {

SceneDescription openScene(const std::string& actorExtra, int frames = 300) {
  const std::string text = R"({"format": "geppetto-scene/1", "fps": 25, "frames": )" + std::to_string(frames) +
                           R"(, "seed": 3, "objects": [], "actors": [{"id": "anna", "position": [0, 0, 0], "yaw": 0)" +
                           actorExtra + "}]}";
  return parseSceneText(text, "test.json");
}

TEST(NavigationAgent, WalksToItsDestinationDrivingTheBodyAndArrives) {
  Simulation sim(openScene(R"(, "destinations": [[0, 0, 6]])", 250));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(recs[0]["actors"]["anna"]["state"], "walking");
  const glm::vec3 end = navtest::rootOf(recs.back(), "anna");
  EXPECT_NEAR(end.x, 0.0f, 0.15f);
  EXPECT_NEAR(end.z, 6.0f, 0.4f);
  EXPECT_EQ(recs.back()["actors"]["anna"]["state"], "standing");
  EXPECT_TRUE(recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>());
  EXPECT_EQ(navtest::events(recs, "arrived", "anna").size(), 1u);
  // Mid-walk the body object moves at the cycle's speed (within 15%), and the planted foot alternates.
  const NavigationAgent* nav = static_cast<NavigationAgent*>(sim.timeline().findAgent("navigation.anna"));
  ASSERT_NE(nav, nullptr);
  const float v = (navtest::rootOf(recs[100], "anna").z - navtest::rootOf(recs[50], "anna").z) / 2.0f;
  EXPECT_NEAR(v, nav->walker().cycle().speed(), 0.15f * nav->walker().cycle().speed());
  int swaps = 0;
  for (size_t i = 1; i < 100; ++i)
    if (recs[i]["actors"]["anna"]["walk"]["planted"] != recs[i - 1]["actors"]["anna"]["walk"]["planted"]) ++swaps;
  EXPECT_GE(swaps, 3);
  // The walk layer is what the mannequin shows: the posed pelvis is over the body object.
  const auto& a = recs[75]["actors"]["anna"];
  ASSERT_TRUE(a.contains("effectors"));
  EXPECT_NEAR(a["effectors"]["left_foot"][1].get<double>(), 0.0, 0.25);
}

TEST(NavigationAgent, ActorWithoutDestinationsKeepsItsKeyedBody) {
  Simulation sim(openScene("", 50));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(recs.back()["actors"]["anna"]["state"], "standing");
  EXPECT_FALSE(recs.back()["actors"]["anna"]["walk"]["walking"].get<bool>());
  EXPECT_EQ(navtest::rootOf(recs.back(), "anna"), navtest::rootOf(recs[0], "anna"));
  EXPECT_TRUE(sim.findActor("anna")->body().position.followsKeys());
}

// A stand-in for a competence or a script: writes one value (a walk request, a place) to a comm
// at a given frame.
template <class T>
class WriteAt final : public Agent {
 public:
  WriteAt(Comm<T>& c, int frame, T v) : Agent("test.write_at"), c_(c), frame_(frame), v_(v) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& ctx) override {
    if (ctx.frame == frame_) c_.set(v_);
  }

 private:
  Comm<T>& c_;
  int frame_;
  T v_;
};

TEST(NavigationAgent, WalkRequestReplacesThePathAndFacesTheEndHeading) {
  Simulation sim(openScene(R"(, "destinations": [[0, 0, 20]])", 300));
  auto& req = sim.timeline().root().child("actors").child("anna").child("walk").get<WalkRequest>("request");
  sim.timeline().add<WriteAt<WalkRequest>>(req, 25, WalkRequest{glm::vec3(3, 0, 4), 90.0f, 1, 7});
  const auto recs = navtest::run(sim);
  const glm::vec3 end = navtest::rootOf(recs.back(), "anna");
  EXPECT_NEAR(end.x, 3.0f, 0.4f);
  EXPECT_NEAR(end.z, 4.0f, 0.4f);
  EXPECT_NEAR(recs.back()["actors"]["anna"]["yaw"].get<double>(), 90.0, 3.0);
  EXPECT_TRUE(recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>());
}

TEST(NavigationAgent, APlaceWritePutsTheBodyThereStandingWithItsPathDropped) {
  // Walking to (0, 20), written at frame 60 (by an agent of the same phase, so the navigation agent
  // may read it in the next frame): put at (30, -5), it stands there from then on and never walks
  // again (the rest of its path is gone).
  Simulation sim(openScene(R"(, "destinations": [[0, 0, 20]])", 160));
  auto& place = sim.timeline().root().child("actors").child("anna").child("walk").get<glm::vec3>("place");
  sim.timeline().add<WriteAt<glm::vec3>>(place, 60, glm::vec3(30, 7, -5));
  const auto recs = navtest::run(sim);
  EXPECT_TRUE(recs[59]["actors"]["anna"]["walk"]["walking"].get<bool>());
  const glm::vec3 before = navtest::rootOf(recs[59], "anna");
  EXPECT_GT(before.z, 1.5f);
  EXPECT_LT(before.z, 8.0f);
  for (size_t f = 61; f < recs.size(); ++f) {
    const auto& a = recs[f]["actors"]["anna"];
    const glm::vec3 at = navtest::rootOf(recs[f], "anna");
    ASSERT_NEAR(at.x, 30.0f, 0.15f) << "frame " << f;
    ASSERT_NEAR(at.z, -5.0f, 0.15f) << "frame " << f;
    ASSERT_FALSE(a["walk"]["walking"].get<bool>()) << "frame " << f;
    ASSERT_TRUE(a["walk"]["arrived"].get<bool>()) << "frame " << f;
    ASSERT_EQ(a["state"], "standing") << "frame " << f;
  }
}

TEST(NavigationAgent, ScrubbingAndRecomputingAreBitIdentical) {
  // Two walkers meeting head on: walking, avoidance and attention state all take part.
  const std::string text = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 200, "seed": 5, "objects": [
      {"id": "post", "shape": {"box": [0.4, 2, 0.4]}, "position": [0.1, 0, 6], "flags": ["avoid"]}],
    "actors": [{"id": "anna", "position": [0, 0, 0], "yaw": 0, "destinations": [[0, 0, 14]]},
               {"id": "bob", "position": [0.2, 0, 14], "yaw": 180, "destinations": [[0.2, 0, 0]]}]})";
  Simulation sim(parseSceneText(text, "scrub.json"));
  const test::FrameRecording rec = test::recordFrames(sim, 200);
  test::expectCachedAndRecomputedIdentical(sim, rec, {0, 63, 199, 12}, 50);
  // A fresh simulation gives the same dump.
  Simulation again(parseSceneText(text, "scrub.json"));
  const auto recs = navtest::run(again);
  for (size_t f = 0; f < recs.size(); ++f) ASSERT_EQ(recs[f].dump(), rec.dumps[f]) << "fresh run, frame " << f;
}

TEST(NavigationAgent, CrowdSteeringIsInTheSnapshotsToo) {
  // Eight walkers swapping places across a circle with crowd steering on: all of its state (the
  // crowd flag, the stand, the saved way on, the next choice's time) must come back on a restore.
  std::string actors;
  for (int k = 0; k < 8; ++k) {
    const double a = k * 3.14159265358979 / 4, x = 4 * std::sin(a), z = 4 * std::cos(a);
    const double yaw = std::fmod(k * 45.0 + 180.0, 360.0);
    actors += std::string(k ? "," : "") + R"({"id": "w)" + std::to_string(k) + R"(", "position": [)" + std::to_string(x) +
              ", 0, " + std::to_string(z) + R"(], "yaw": )" + std::to_string(yaw) + R"(, "destinations": [[)" + std::to_string(-x) +
              ", 0, " + std::to_string(-z) + R"(]], "walking": {"crowd_steering": true, "body_radius": 0.4}})";
  }
  const std::string text = R"({"format": "geppetto-scene/1", "fps": 20, "frames": 480, "seed": 7, "objects": [], "actors": [)" +
                           actors + "]}";
  Simulation sim(parseSceneText(text, "crowd.json"));
  const test::FrameRecording rec = test::recordFrames(sim, 480);
  // They meet in the middle: crowd steering stands some of them there for a while.
  int stopped = 0;
  for (const std::string& d : rec.dumps) stopped += d.find("\"stopped\"") != std::string::npos;
  EXPECT_GT(stopped, 0);
  test::expectCachedAndRecomputedIdentical(sim, rec, {100, 30, 479}, 40);
  // Every walker gets across (8 m, about 8 s alone), within 0.5 m of its goal, in 24 s.
  const auto& last = nlohmann::json::parse(rec.dumps.back());
  for (int k = 0; k < 8; ++k) {
    const double a = k * 3.14159265358979 / 4;
    const glm::vec3 at = navtest::rootOf(last, "w" + std::to_string(k));
    EXPECT_LT(std::hypot(at.x + 4 * std::sin(a), at.z + 4 * std::cos(a)), 0.5) << "w" << k;
  }
}

}  // namespace
}  // namespace gp
