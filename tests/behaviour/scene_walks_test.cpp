// "Walk to" commands (ActorDesc.walks, the viewer's "Walk to it"): at its time the actor sets off
// for the object and stops beside it, not in it; a floor point with face_yaw ends facing that way;
// a walk to an unknown object is refused naming it; the command round-trips through the scene file.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/scene/document.h"
#include "agents/scene/scene_walks.h"
#include "agents/scene/simulation.h"

namespace gp {
namespace {

const char* kWalksScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 300, "seed": 5,
  "objects": [{"id": "can", "shape": {"box": [0.3, 0.8, 0.3]}, "position": [0, 0, 4]}],
  "actors": [{"id": "anna", "position": [0, 0, 0], "walks": [{"time": 1.0, "object": "can"}]}]})";

TEST(SceneWalks, TheActorSetsOffAtTheCommandsTimeAndStopsBesideTheObject) {
  Simulation sim(parseSceneText(kWalksScene, "w.json"));
  Actor& a = *sim.findActor("anna");
  auto pos = [&](int f) {
    sim.timeline().goTo(f);
    return *a.body().position.ptr();
  };
  EXPECT_LT(glm::length(pos(24) - glm::vec3(0)), 1e-4f) << "still standing before the command's frame";
  EXPECT_GT(pos(100).z, 0.5f) << "walking towards the can by 4 s";
  const glm::vec3 end = pos(299);
  const PhysicalObject& can = *sim.world().find("can");
  const float gap = 4.0f - end.z;
  EXPECT_NEAR(end.x, 0.0f, 0.15f);
  EXPECT_GT(gap, can.footprintRadius() + kBodyRadius - 0.05f) << "beside the can, not in it: z " << end.z;
  EXPECT_LT(gap, can.footprintRadius() + kBodyRadius + SceneWalks::kClearance + 0.4f) << "but close enough to reach: z " << end.z;
  EXPECT_EQ(*a.state.ptr(), "standing");
}

TEST(SceneWalks, AFloorPointWithAHeadingEndsFacingIt) {
  SceneDescription s = parseSceneText(kWalksScene, "w.json");
  s.actors[0].walks = {WalkToDesc{0.5, "", glm::vec3(2, 0, 3), 90.0}};
  Simulation sim(s);
  Actor& a = *sim.findActor("anna");
  sim.timeline().goTo(299);
  const glm::vec3 p = *a.body().position.ptr();
  EXPECT_LT(glm::distance(glm::vec2(p.x, p.z), glm::vec2(2, 3)), 0.3f) << p.x << " " << p.z;
  const float yaw = a.yawDeg();
  EXPECT_LT(std::fabs(std::remainder(yaw - 90.0f, 360.0f)), 15.0f) << yaw;
}

TEST(SceneWalks, ABadWalkIsRefusedNamingItAndACommandRoundTrips) {
  try {
    parseSceneText(R"({"format": "geppetto-scene/1", "actors": [{"id": "anna", "walks": [{"time": 1, "object": "nope"}]}]})", "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("actors[0].walks[0].object"), std::string::npos) << e.what();
  }
  try {
    parseSceneText(R"({"format": "geppetto-scene/1", "actors": [{"id": "anna", "walks": [{"time": 1}]}]})", "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("exactly one of"), std::string::npos) << e.what();
  }
  const SceneDescription s = parseSceneText(kWalksScene, "w.json");
  const SceneDescription back = parseScene(sceneToJson(s), "again.json");
  EXPECT_EQ(back.actors[0].walks, s.actors[0].walks);
}

}  // namespace
}  // namespace gp
