// Catching (issue 7 item 3; thesis Figures 5.11-5.13) and putting a ball on a shelf (item 4;
// Figures 5.19-5.20), checked over the dump.
#include <gtest/gtest.h>

#include "competence_test_util.h"

namespace gp {
namespace {

using nlohmann::json;
using test::repoPath;
using test::v3;

constexpr float kBallRadius = 0.12f;

glm::vec3 ballCentre(const json& r) { return v3(r["objects"]["ball"]["position"]) + glm::vec3(0, kBallRadius, 0); }
float handGap(const json& r, const char* actor, const char* hand) {
  return glm::length(v3(r["actors"][actor]["effectors"][hand]) - ballCentre(r)) - kBallRadius;
}

TEST(CompetenceCatch, AnAttentiveActorCatchesTheThrownBall) {
  const auto d = test::runScene(test::shippedScene("competence_catch.json"));
  const int start = test::eventFrame(d, "competence_start", "kim");
  ASSERT_GT(start, 15) << "the competence starts only once the ball is thrown and close enough";
  // It started when the time to contact matched the motion's 1.2 s to its contact point.
  const int contact = test::eventFrame(d, "competence_contact", "kim");
  ASSERT_EQ(contact, start + 36);
  const json& r = d[static_cast<size_t>(contact)];
  EXPECT_LT(handGap(r, "kim", "left_hand"), 0.10f);
  EXPECT_LT(handGap(r, "kim", "right_hand"), 0.10f);
  // Before the start the actor was aware of the ball (it saw it coming).
  bool aware = false;
  for (const auto& e : d[static_cast<size_t>(start - 1)]["actors"]["kim"].value("aware", json::array())) aware |= e == "ball";
  EXPECT_TRUE(aware);
  // Held after the catch: the ball stays by the left hand, it does not fly on.
  for (int f = contact + 1; f < contact + 15 && f < static_cast<int>(d.size()); ++f)
    EXPECT_LT(handGap(d[static_cast<size_t>(f)], "kim", "left_hand"), 0.10f) << f;
}

TEST(CompetenceCatch, AnActorLookingTheOtherWayDoesNotCatchIt) {
  const auto d = test::runScene(test::shippedScene("competence_catch_unaware.json"));
  EXPECT_EQ(test::eventFrame(d, "competence_start", "kim"), -1);
  // Nothing holds the ball: it flies past her and lands behind her (the attentive actor keeps it).
  const auto caught = test::runScene(test::shippedScene("competence_catch.json"));
  const int contact = test::eventFrame(caught, "competence_contact", "kim");
  ASSERT_GT(contact, 0);
  const json& last = d.back();
  EXPECT_LT(v3(last["objects"]["ball"]["position"]).y, 0.01f) << "on the ground";
  EXPECT_LT(v3(last["objects"]["ball"]["position"]).z, 0.0f) << "behind her";
  EXPECT_GT(v3(caught.back()["objects"]["ball"]["position"]).y, 0.5f) << "in the attentive actor's hands";
  EXPECT_LT(handGap(caught.back(), "kim", "left_hand"), 0.10f);
  for (const auto& r : d) {
    bool aware = false;
    for (const auto& e : r["actors"]["kim"].value("aware", json::array())) aware |= e == "ball";
    if (r["frame"].get<int>() < contact) { EXPECT_FALSE(aware) << r["frame"]; }
  }
}

// Only an object on a collision course is reacted to (5.6.2; the constant-bearing collision
// detector of 3.5.1 on the fixated ball): the same throw 2 m to her left is seen and looked at,
// but its bearing changes, so she does not try to catch it.
TEST(CompetenceCatch, ABallThatWillLandBesideHerIsNotReactedTo) {
  const auto d = test::runScene(test::shippedScene("competence_catch_wide.json"));
  EXPECT_EQ(test::eventFrame(d, "competence_start", "kim"), -1);
  int aware = 0, fixated = 0;
  for (const auto& r : d) {
    const json& a = r["actors"]["kim"];
    for (const auto& e : a.value("aware", json::array())) aware += e == "ball";
    fixated += a["focus"].is_object() && a["focus"].value("object", "") == "ball" && r["frame"].get<int>() > 15;
    EXPECT_EQ(a["competence"].value("phase", ""), "reacting") << r["frame"];
  }
  EXPECT_GT(aware, 30) << "she saw it";
  EXPECT_GT(fixated, 5) << "she looked at it in flight";
  EXPECT_LT(std::fabs(v3(d.back()["objects"]["ball"]["position"]).x - 2.0f), 0.05f) << "it landed beside her";
}

TEST(CompetenceShelf, LooksAtTheBallPickingItUpAndAtTheShelfPuttingItDown) {
  const auto d = test::runScene(test::shippedScene("competence_shelf.json"));
  const int start = test::eventFrame(d, "competence_start", "lee");
  ASSERT_EQ(start, 9);  // 0.3 s
  auto focusAt = [&](int f) {
    const json& a = d[static_cast<size_t>(f)]["actors"]["lee"];
    return a["focus"].is_object() ? std::pair(a["focus"].value("object", ""), a.value("look_source", "")) : std::pair(std::string(), std::string());
  };
  EXPECT_EQ(focusAt(start), std::pair(std::string("red_ball"), std::string("immediate")));
  const int place = start + static_cast<int>(std::ceil(2.4 * 30 - 1e-6));
  EXPECT_EQ(focusAt(place), std::pair(std::string("shelf"), std::string("immediate")));
  // Picked up at the ball (1.4 s) and put on the moved shelf (3.2 s): the two contacts each move
  // the same hand, and the ball goes with it.
  const int grasp = start + 42, release = start + 96;
  // The ball is taken where it lay: at the grasp the palm is at it (the competence keeps the
  // attention manager's torso twist from carrying the full-reach hand off it).
  const json& g = d[static_cast<size_t>(grasp)];
  const glm::vec3 ball0 = v3(d[0]["objects"]["red_ball"]["position"]) + glm::vec3(0, 0.05f, 0);
  EXPECT_LT(glm::length(v3(g["actors"]["lee"]["effectors"]["right_hand"]) - ball0), 0.02f);
  // The hand reaches the moved shelf (15 cm further forward than in the original motion) at 3.2 s.
  const json& rel = d[static_cast<size_t>(release)];
  const glm::vec3 hand = v3(rel["actors"]["lee"]["effectors"]["right_hand"]);
  EXPECT_NEAR(hand.z, 0.33f + 0.15f, 0.02f);
  EXPECT_NEAR(hand.x, 0.36f, 0.02f);
  // The ball is put down on the shelf's top and stays there.
  const glm::vec3 put = v3(rel["objects"]["red_ball"]["position"]);
  const glm::vec3 shelf = v3(d[0]["objects"]["shelf"]["position"]);
  EXPECT_LT(std::fabs(put.x - shelf.x), 0.15f);
  EXPECT_LT(std::fabs(put.z - shelf.z), 0.15f);
  EXPECT_NEAR(put.y, 1.35f, 0.10f);
  for (size_t f = static_cast<size_t>(release); f < d.size(); ++f) EXPECT_EQ(v3(d[f]["objects"]["red_ball"]["position"]), put);
}

}  // namespace
}  // namespace gp
