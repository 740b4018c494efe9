// Converting SteerSuite test cases into Geppetto scenes: actors, obstacles, camera, headings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "steersuite_common.h"
#include "world/scene_file.h"
#include "world/steersuite/steersuite_scene.h"

using namespace gp::steersuite;

TEST(SteersuiteScene, HeadingBecomesYaw) {
  EXPECT_NEAR(headingToYaw(0, 1), 0, 1e-9);     // +z is our forward
  EXPECT_NEAR(headingToYaw(1, 0), 90, 1e-9);    // +x: yaw turns from +z towards +x
  EXPECT_NEAR(headingToYaw(-1, 0), -90, 1e-9);
  EXPECT_NEAR(std::abs(headingToYaw(0, -1)), 180, 1e-9);
  EXPECT_NEAR(headingToYaw(0.982911f, -0.184081f), std::atan2(0.982911, -0.184081) * 180 / M_PI, 1e-4);
  EXPECT_EQ(headingToYaw(0, 0), 0);
}

TEST(SteersuiteScene, EveryPublicCaseConvertsToAValidScene) {
  for (const char* sub : {"", "more"})
    for (const auto& e : std::filesystem::directory_iterator(gp_test::steersuiteDir() / sub)) {
      if (e.path().extension() != ".xml") continue;
      SCOPED_TRACE(e.path().string());
      const ExpandedCase x = expandTestCase(readTestCase(e.path().string()));
      const ConvertedCase c = convertToScene(x);
      EXPECT_EQ(c.scene.actors.size(), x.agents.size() + x.emitters.size());
      EXPECT_EQ(c.scene.objects.size(), x.obstacles.size());
      EXPECT_EQ(c.actors.size(), c.scene.actors.size());
      EXPECT_EQ(c.scene.fps, 20);
      EXPECT_GE(c.timeLimit, 10.0);
      for (const gp::ObjectDesc& o : c.scene.objects) {
        EXPECT_EQ(o.flags, (std::vector<std::string>{"avoid", "occluding"}));
        const double h = o.shape.kind == gp::ShapeDesc::Cylinder ? o.shape.height : o.shape.box.y;
        EXPECT_GE(h, 2.5);
      }
    }
}

TEST(SteersuiteScene, Crossing3ActorsObstaclesAndCamera) {
  const ExpandedCase x = expandTestCase(readTestCase(gp_test::steersuiteCase("crossing-3.xml")));
  const ConvertedCase c = convertToScene(x);
  ASSERT_EQ(c.scene.actors.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const gp::ActorDesc& a = c.scene.actors[i];
    const Agent& s = x.agents[i];
    EXPECT_EQ(a.id, "agent" + std::to_string(i));
    EXPECT_FLOAT_EQ(a.position.x, s.position.x);
    EXPECT_FLOAT_EQ(a.position.z, s.position.z);
    EXPECT_NEAR(a.yaw, headingToYaw(s.direction.x, s.direction.z), 1e-9);
    ASSERT_EQ(a.destinations.size(), s.goals.size());
    EXPECT_FLOAT_EQ(a.destinations.back().x, s.goals.back().targetLocation.x);
    EXPECT_FLOAT_EQ(a.destinations.back().z, s.goals.back().targetLocation.z);
    EXPECT_NEAR(a.walking.at("max_speed").get<double>(), s.goals[0].desiredSpeed, 1e-6);
    EXPECT_FLOAT_EQ(c.actors[i].radius, 0.5f);
  }
  // The two agents have different desired speeds (1.25 and 1.35).
  EXPECT_NE(c.scene.actors[0].walking.at("max_speed").get<double>(), c.scene.actors[1].walking.at("max_speed").get<double>());
  ASSERT_FALSE(c.scene.cameras.empty());
  EXPECT_EQ(c.scene.cameras[0].name, "suggested");
  EXPECT_FLOAT_EQ(c.scene.cameras[0].position.y, x.source.cameras[0].position.y);
  // The time limit is at least three times the longest straight-line time at the desired speed.
  double longest = 0;
  for (const Agent& a : x.agents)
    longest = std::max<double>(longest, glm::length(glm::vec2(a.goals[0].targetLocation.x - a.position.x, a.goals[0].targetLocation.z - a.position.z)) /
                                    a.goals[0].desiredSpeed);
  EXPECT_GE(c.timeLimit, 3 * longest - 1e-6);
  EXPECT_LE(c.timeLimit, std::max(10.0, 3 * longest) + 0.05 + 1e-6);
}

TEST(SteersuiteScene, ObstacleShapes) {
  // simple-obstacle-example: one circle, one oriented box (thetaY 20).
  const ExpandedCase x = expandTestCase(readTestCase(gp_test::steersuiteCase("simple-obstacle-example.xml")));
  const ConvertedCase c = convertToScene(x);
  int cylinders = 0, rotated = 0;
  for (size_t i = 0; i < x.obstacles.size(); ++i) {
    const gp::ObjectDesc& o = c.scene.objects[i];
    if (x.obstacles[i].kind == ObstacleSpec::Circle) {
      ++cylinders;
      EXPECT_EQ(o.shape.kind, gp::ShapeDesc::Cylinder);
      EXPECT_FLOAT_EQ(static_cast<float>(o.shape.radius), x.obstacles[i].radius);
    }
    if (x.obstacles[i].kind == ObstacleSpec::OrientedBox) {
      ++rotated;
      EXPECT_NEAR(o.yaw, 20, 1e-6);
      EXPECT_FLOAT_EQ(o.shape.box.x, x.obstacles[i].size.x);
      EXPECT_FLOAT_EQ(o.shape.box.z, x.obstacles[i].size.z);
    }
  }
  EXPECT_EQ(cylinders, 1);
  EXPECT_EQ(rotated, 1);
  // An axis-aligned box keeps its footprint, centred.
  const ExpandedCase f = expandTestCase(readTestCase(gp_test::steersuiteCase("forest.xml")));
  const ConvertedCase fc = convertToScene(f);
  const gp::ObjectDesc& tree = fc.scene.objects[4];
  EXPECT_NEAR(tree.position.x, 0.5 * (12.886869 + 13.866869), 1e-4);
  EXPECT_NEAR(tree.shape.box.x, 0.98, 1e-4);
  // The converted scene survives a save and load.
  const auto tmp = std::filesystem::temp_directory_path() / "steersuite_scene_test_forest.json";
  gp::saveScene(fc.scene, tmp.string());
  const gp::SceneDescription back = gp::loadScene(tmp.string());
  std::filesystem::remove(tmp);
  EXPECT_EQ(back.actors.size(), 500u);
  EXPECT_EQ(back.objects.size(), 700u);
}
