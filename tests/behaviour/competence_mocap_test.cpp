// Real captured motion (issue 7 item 5): a drinking competence built through the designer's API
// from CMU 14_37 (standing; the hand holds a soda from the start and raises it to the mouth), with
// the can as a contact at the first frame and a HandleAction for the whole clip. Invoked with the
// can 20 cm from its original place.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "competence_test_util.h"

namespace gp {
namespace {

using nlohmann::json;
using test::q4;
using test::v3;

TEST(CompetenceMocap, CapturedDrinkStartsAtTheMovedCanAndStillReachesTheMouth) {
  const char* shared = std::getenv("GEPPETTO_SHARED");
  const std::string bvh = std::string(shared ? shared : "") + "/mocap/cmu-daz/14_37.bvh";
  if (!shared || !std::filesystem::exists(bvh)) GTEST_SKIP() << "no " << bvh;
  CompetenceDesigner d;
  d.loadMotion(bvh, "cmu-daz");
  const MotionAdapter plain = d.adapter();
  const Skeleton sk = Skeleton::mannequin();
  // The original motion's mouth (a point below and in front of the eyes) and the hand nearest it.
  auto mouthAt = [&](double t) {
    Pose p;
    plain.sample(t, p);
    const auto j = forwardKinematics(sk, p, plain.motionRoot());
    const glm::vec3 eyes = 0.5f * (j[static_cast<size_t>(Role::LeftEye)].translation + j[static_cast<size_t>(Role::RightEye)].translation);
    return eyes + j[static_cast<size_t>(Role::Head)].rotation * glm::vec3(0, -0.08f, 0.05f);
  };
  double best[2] = {1e9, 1e9}, bestT[2] = {0, 0};
  const EndEffector hands[2] = {EndEffector::LeftHand, EndEffector::RightHand};
  for (double t = 0; t <= plain.length(); t += 1.0 / 30)
    for (int h = 0; h < 2; ++h) {
      const double dist = glm::length(plain.effector(hands[h], t) - mouthAt(t));
      if (dist < best[h]) best[h] = dist, bestT[h] = t;
    }
  const int h = best[0] < best[1] ? 0 : 1;
  const char* handName = h == 0 ? "left_hand" : "right_hand";
  const glm::vec3 palm0 = plain.effector(hands[h], 0.0);
  ASSERT_GT(glm::length(palm0 - mouthAt(0)), 0.3f) << "the clip starts with the soda away from the mouth";
  // The designer: a place-holder where the can is at the first frame (its bottom 6 cm below the
  // palm), a contact point there, one period holding it.
  const glm::vec3 placeholder = palm0 - glm::vec3(0, 0.06f, 0);
  d.addContact("can", placeholder);
  d.addContactPoint("can", hands[h], 0.0, 0.25, Falloff::Linear, true);
  d.setHoldEffector("can", hands[h]);
  d.addPeriod("drink", 0.0);
  d.setParam("drink", "hold", test::fixedAt(1), "can");
  const std::string file = testing::TempDir() + "/mocap_drink.json";
  d.save(file);

  SceneDescription s;
  s.fps = 30;
  s.frames = static_cast<int>(plain.length() * 30);
  ObjectDesc can;
  can.id = "can";
  can.shape.kind = ShapeDesc::Cylinder;
  can.shape.radius = 0.033;
  can.shape.height = 0.12;
  can.position = placeholder + glm::vec3(0, 0, 0.2f);  // 20 cm further forward
  s.objects.push_back(can);
  ActorDesc a;
  a.id = "ada";
  CompetenceInvocationDesc inv;
  inv.time = 0;
  inv.file = file;
  inv.contacts["can"] = std::string("can");
  a.competences.push_back(inv);
  s.actors.push_back(a);
  const auto dump = test::runScene(s);
  auto palm = [&](const json& r) { return v3(r["actors"]["ada"]["effectors"][handName]); };
  // The hand starts at the can (its centre, 6 cm above its bottom).
  EXPECT_LT(glm::length(palm(dump[0]) - (v3(dump[0]["objects"]["can"]["position"]) + glm::vec3(0, 0.06f, 0))), 0.01f);
  // The can goes with the hand: a constant transform relative to it.
  auto rel = [&](const json& r) {
    const glm::quat q = glm::normalize(q4(r["actors"]["ada"]["effector_orientations"][handName]));
    return glm::conjugate(q) * (v3(r["objects"]["can"]["position"]) - palm(r));
  };
  const glm::vec3 rel0 = rel(dump[0]);
  float moved = 0;
  for (const auto& r : dump) {
    EXPECT_LT(glm::length(rel(r) - rel0), 0.001f) << r["frame"];
    moved = std::max(moved, glm::length(v3(r["objects"]["can"]["position"]) - can.position));
  }
  EXPECT_GT(moved, 0.3f);
  // The falloff leaves the mouth end alone: where the original hand came nearest the mouth the
  // adapted one is within 3 cm of it, so it comes as near the mouth.
  const size_t f = static_cast<size_t>(std::lround(bestT[h] * 30));
  ASSERT_LT(f, dump.size());
  EXPECT_LT(glm::length(palm(dump[f]) - plain.effector(hands[h], bestT[h])), 0.03f);
  EXPECT_LT(glm::length(palm(dump[f]) - mouthAt(bestT[h])), best[h] + 0.03);
}

}  // namespace
}  // namespace gp
