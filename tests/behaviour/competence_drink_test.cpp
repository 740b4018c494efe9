// Drinking with a friend (issue 7 item 1; thesis Figures 5.15-5.18), checked over the dump.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "competence_test_util.h"

namespace gp {
namespace {

using nlohmann::json;
using test::q4;
using test::repoPath;
using test::v3;

constexpr double kFps = 30;
constexpr float kCanHalfHeight = 0.06f;  // m

glm::vec3 canCentre(const json& rec) {
  const json& c = rec["objects"]["can1"];
  return v3(c["position"]) + q4(c["orientation"]) * glm::vec3(0, kCanHalfHeight, 0);
}
glm::vec3 hand(const json& rec) { return v3(rec["actors"]["anna"]["effectors"]["left_hand"]); }
int motionFrame(int start, double t) { return start + static_cast<int>(std::ceil(t * kFps - 1e-6)); }

// Shared run of the Figure 5.15 scene (the dump is the same for every test that reads it).
const std::vector<json>& drinkDump() {
  static const std::vector<json> d = test::runScene(test::shippedScene("competence_drink.json"));
  return d;
}

TEST(CompetenceDrink, HandMeetsTheMovedCanAtTheContactFrame) {
  const auto& d = drinkDump();
  const int start = test::eventFrame(d, "competence_start", "anna");
  ASSERT_EQ(start, 15);  // invoked at 0.5 s
  // The can stands 30 cm from where the original motion had it.
  const glm::vec3 original(0.25f, 0.89f, 0.36f);
  EXPECT_NEAR(glm::length(v3(d[0]["objects"]["can1"]["position"]) - original), 0.30f, 0.01f);
  const int contact = motionFrame(start, 1.3);
  const json* ev = nullptr;
  for (const auto& e : d[static_cast<size_t>(contact)]["events"])
    if (e["type"] == "competence_contact") ev = &e;
  ASSERT_NE(ev, nullptr) << "no competence_contact event at frame " << contact;
  EXPECT_EQ((*ev)["object"], "can1");
  const float miss = glm::length(hand(d[static_cast<size_t>(contact)]) - canCentre(d[static_cast<size_t>(contact)]));
  EXPECT_LT(miss, 0.01f) << "palm to can centre at the grasp";
  // Without the adaptation the palm would be where the original motion had it: 30 cm away.
  EXPECT_EQ(d[static_cast<size_t>(contact)]["actors"]["anna"]["state"], "acting");
  EXPECT_EQ(d[static_cast<size_t>(contact)]["actors"]["anna"]["competence"]["period"], "lift");
}

TEST(CompetenceDrink, CanFollowsTheHandFromGraspToPutDownAndStaysStillOtherwise) {
  const auto& d = drinkDump();
  const int start = test::eventFrame(d, "competence_start", "anna");
  const int grasp = motionFrame(start, 1.3), release = motionFrame(start, 4.2);
  auto relative = [&](int f) {
    const json& r = d[static_cast<size_t>(f)];
    const glm::quat qh = glm::normalize(q4(r["actors"]["anna"]["effector_orientations"]["left_hand"]));
    const glm::vec3 off = glm::conjugate(qh) * (v3(r["objects"]["can1"]["position"]) - hand(r));
    return std::pair(off, glm::normalize(glm::conjugate(qh) * q4(r["objects"]["can1"]["orientation"])));
  };
  const auto [off0, rot0] = relative(grasp);
  float travelled = 0;
  for (int f = grasp; f < release; ++f) {
    const auto [off, rot] = relative(f);
    EXPECT_LT(glm::length(off - off0), 0.001f) << "frame " << f;
    const float angle = glm::degrees(2.0f * std::acos(std::min(1.0f, std::fabs(glm::dot(rot, rot0)))));
    EXPECT_LT(angle, 1.0f) << "frame " << f;
    travelled = std::max(travelled, glm::length(v3(d[static_cast<size_t>(f)]["objects"]["can1"]["position"]) -
                                                v3(d[0]["objects"]["can1"]["position"])));
  }
  EXPECT_GT(travelled, 0.3f) << "the can was lifted to the mouth";
  // The hand tips on the way to the mouth, and the can tips with it.
  const auto rotAtMouth = q4(d[static_cast<size_t>(motionFrame(start, 2.8))]["objects"]["can1"]["orientation"]);
  EXPECT_GT(glm::degrees(2.0f * std::acos(std::min(1.0f, std::fabs(rotAtMouth.w)))), 5.0f);
  // Still before the grasp and after the put-down; put back where it was taken from.
  const glm::vec3 before = v3(d[0]["objects"]["can1"]["position"]);
  for (int f = 0; f < grasp; ++f) EXPECT_EQ(v3(d[static_cast<size_t>(f)]["objects"]["can1"]["position"]), before) << f;
  const glm::vec3 after = v3(d[static_cast<size_t>(release)]["objects"]["can1"]["position"]);
  for (size_t f = static_cast<size_t>(release); f < d.size(); ++f) EXPECT_EQ(v3(d[f]["objects"]["can1"]["position"]), after) << f;
  EXPECT_LT(glm::length(after - before), 0.02f);
}

TEST(CompetenceDrink, FriendMonitoredCanGlancedHeadStillWhileDrinking) {
  const auto& d = drinkDump();
  const int start = test::eventFrame(d, "competence_start", "anna");
  int friendMonitor = 0, canMonitor = 0;
  bool friendGlanced = false, canGazed = false;
  for (const auto& r : d) {
    const json& a = r["actors"]["anna"];
    if (!a.contains("look_source") || a["look_source"] != "monitor" || !a["focus"].is_object()) continue;
    const std::string o = a["focus"].value("object", "");
    if (o == "bob") friendMonitor++, friendGlanced |= a["look"] == "glance";
    if (o == "can1") canMonitor++, canGazed |= a["look"] == "gaze";
  }
  EXPECT_GT(friendMonitor, 10) << "frames spent monitoring the friend";
  EXPECT_GT(canMonitor, 0);
  EXPECT_FALSE(friendGlanced) << "looks at the friend are gazes";
  EXPECT_FALSE(canGazed) << "looks at the can are glances";
  // The head does not move while drinking (2.3 s to 3.3 s of the motion).
  const int d0 = motionFrame(start, 2.3), d1 = motionFrame(start, 3.3);
  const json& h0 = d[static_cast<size_t>(d0)]["actors"]["anna"]["head"];
  for (int f = d0; f < d1; ++f) {
    const json& h = d[static_cast<size_t>(f)]["actors"]["anna"]["head"];
    EXPECT_NEAR(h["yaw"].get<double>(), h0["yaw"].get<double>(), 0.01) << f;
    EXPECT_NEAR(h["pitch"].get<double>(), h0["pitch"].get<double>(), 0.01) << f;
  }
  // After the competence its monitors are purged: the look in progress ends and no new monitor
  // look starts.
  const int end = test::eventFrame(d, "competence_end", "anna");
  ASSERT_GT(end, 0);
  for (size_t f = static_cast<size_t>(end) + 1; f < d.size(); ++f) {
    bool shift = false;
    for (const auto& e : d[f]["events"]) shift |= e["type"] == "attention_shift" && e.value("actor", "") == "anna";
    if (shift) { EXPECT_NE(d[f]["actors"]["anna"].value("look_source", ""), "monitor") << f; }
  }
}

// Immediate looks at each period start: the first success wins, so for contacts tested in order
// (can, then friend) the friend's rate is (1 - p_can) * p_friend. A CI size by default, 500 seeds
// with GEPPETTO_FULL=1.
TEST(CompetenceDrink, ImmediateLookRatesFollowFirstSuccessWins) {
  const int seeds = std::getenv("GEPPETTO_FULL") ? 500 : 80;
  const SceneDescription s = test::shippedScene("competence_drink.json");
  const Competence c = loadCompetence(repoPath("motions/competences/drink.json"));
  const int start = 15;
  std::vector<int> frames;
  for (const Period& p : c.periods) frames.push_back(motionFrame(start, p.start));
  std::vector<std::array<int, 2>> hits(frames.size(), {0, 0});
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto d = test::runScene(s, frames.back() + 1, static_cast<uint64_t>(seed));
    for (size_t k = 0; k < frames.size(); ++k) {
      const json& r = d[static_cast<size_t>(frames[k])];
      // A request shows as the look it starts, or as the attention manager's refusal of it as busy
      // (an earlier immediate look is still running) naming its object.
      bool shift = false;
      std::string refused;
      for (const auto& e : r["events"]) {
        if (e.value("actor", "") != "anna") continue;
        shift |= e["type"] == "attention_shift";
        if (e["type"] == "busy" && e.contains("object")) refused = e["object"];  // only immediate requests are refused as busy
      }
      const json& a = r["actors"]["anna"];
      std::string o = refused;
      if (shift && a.value("look_source", "") == "immediate" && a["focus"].is_object()) o = a["focus"].value("object", "");
      if (o == "can1") hits[k][0]++;
      if (o == "bob") hits[k][1]++;
    }
  }
  for (size_t k = 0; k < frames.size(); ++k) {
    const double p1 = c.value(static_cast<int>(k), "look", "can"), p2 = c.value(static_cast<int>(k), "look", "friend");
    const double expect[2] = {p1, (1 - p1) * p2};
    for (int i = 0; i < 2; ++i) {
      const double rate = static_cast<double>(hits[k][static_cast<size_t>(i)]) / seeds;
      const double se = std::sqrt(std::max(expect[i] * (1 - expect[i]), 1e-12) / seeds);
      SCOPED_TRACE(c.periods[k].name + (i ? " friend" : " can"));
      if (expect[i] == 0) EXPECT_EQ(hits[k][static_cast<size_t>(i)], 0);
      else EXPECT_NEAR(rate, expect[i], 4 * se) << "rate " << rate << " expected " << expect[i];
    }
  }
}

// Figure 5.16: an immediate look at the can as it is picked up, the friend monitored with glances,
// facing forward with the head still while drinking.
TEST(CompetenceDrink, Figure516ImmediateCanGlancedFriendFacingForward) {
  const auto d = test::runScene(test::shippedScene("competence_drink_look_forward.json"));
  const int start = test::eventFrame(d, "competence_start", "anna");
  ASSERT_EQ(start, 15);
  const json& a = d[static_cast<size_t>(start)]["actors"]["anna"];
  EXPECT_EQ(a.value("look_source", ""), "immediate");
  EXPECT_EQ(a["focus"].value("object", ""), "can1");
  int friendGlances = 0, friendGazes = 0;
  for (const auto& r : d) {
    const json& x = r["actors"]["anna"];
    if (x.value("look_source", "") == "monitor" && x["focus"].is_object() && x["focus"].value("object", "") == "bob")
      (x["look"] == "glance" ? friendGlances : friendGazes)++;
  }
  // The competence's monitor requests are glances (peripheral vision may add gazes of its own).
  EXPECT_GT(friendGlances, 0);
  (void)friendGazes;
  // Facing forward: the head comes to the front and then stays still until the drink ends.
  const int d0 = motionFrame(start, 2.3), d1 = motionFrame(start, 3.3);
  int still = -1;
  for (int f = d0; f < d1 && still < 0; ++f) {
    const json& h = d[static_cast<size_t>(f)]["actors"]["anna"]["head"];
    if (std::fabs(h["yaw"].get<double>()) < 2.0 && std::fabs(h["pitch"].get<double>()) < 2.0) still = f;
  }
  ASSERT_GE(still, 0) << "the head never faced forward while drinking";
  EXPECT_LT(still, d0 + 15) << "it should face forward within half a second";
  const json& h0 = d[static_cast<size_t>(still + 1)]["actors"]["anna"]["head"];
  for (int f = still + 1; f < d1; ++f) {
    const json& h = d[static_cast<size_t>(f)]["actors"]["anna"]["head"];
    EXPECT_NEAR(h["yaw"].get<double>(), h0["yaw"].get<double>(), 0.01) << f;
  }
}

// Figure 5.17: no requests; the default direction points at the friend; the head is not kept still.
TEST(CompetenceDrink, Figure517UndirectedTowardsTheFriendHeadFree) {
  double widest = 0;
  int nearFriend = 0, frames = 0;
  for (uint64_t seed : {1, 2, 3, 4}) {
    const auto d = test::runScene(test::shippedScene("competence_drink_undirected.json"), 0, seed);
    const int start = test::eventFrame(d, "competence_start", "anna");
    ASSERT_EQ(start, 15);
    for (const auto& r : d) {
      const json& a = r["actors"]["anna"];
      const std::string src = a.value("look_source", "");
      // The competence asks for nothing (peripheral vision may still make its own requests).
      if (a["focus"].is_object() && a["focus"].value("object", "") == "can1") {
        EXPECT_TRUE(src != "immediate" && src != "monitor") << "frame " << r["frame"] << ": " << src;
      }
      if (src == "undirected_forward") {
        ++frames;
        const glm::vec3 g = v3(a["gaze_dir"]);
        const glm::vec3 toFriend = glm::normalize(glm::vec3(-0.6f, 0, 1.5f));
        nearFriend += glm::dot(glm::normalize(glm::vec3(g.x, 0, g.z)), toFriend) > 0.97f;
      }
    }
    const int d0 = start + 69, d1 = start + 99;
    double lo = 1e9, hi = -1e9;
    for (int f = d0; f < d1; ++f) {
      const double y = d[static_cast<size_t>(f)]["actors"]["anna"]["head"]["yaw"].get<double>();
      lo = std::min(lo, y), hi = std::max(hi, y);
    }
    widest = std::max(widest, hi - lo);
  }
  EXPECT_GT(widest, 1.0) << "with the head free, some run turns it while drinking";
  ASSERT_GT(frames, 0);
  EXPECT_GT(nearFriend, frames / 2) << "undirected forward looks go towards the friend";
}

// Figure 5.18: without secondary actions the can stays on the counter and no requests are made,
// but the motion is still adapted to the can.
TEST(CompetenceDrink, Figure518NoSecondaryActions) {
  const auto d = test::runScene(test::shippedScene("competence_drink_bare.json"));
  const int start = test::eventFrame(d, "competence_start", "anna");
  ASSERT_EQ(start, 15);
  const glm::vec3 can = v3(d[0]["objects"]["can1"]["position"]);
  for (const auto& r : d) {
    EXPECT_EQ(v3(r["objects"]["can1"]["position"]), can);
    const std::string src = r["actors"]["anna"].value("look_source", "");
    EXPECT_TRUE(src != "immediate" && src != "monitor") << src;
  }
  const int contact = motionFrame(start, 1.3);
  EXPECT_LT(glm::length(hand(d[static_cast<size_t>(contact)]) - canCentre(d[static_cast<size_t>(contact)])), 0.01f);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// Scrubbing: frames recomputed from a restored snapshot (the competence's, HandleAction's and the
// held comms' state mid-competence) are identical to the frames of a straight run.
TEST(CompetenceDrink, RecomputedFramesFromASnapshotMatchAStraightRun) {
  const auto& straight = drinkDump();
  Simulation sim(test::shippedScene("competence_drink.json"));
  sim.timeline().goTo(199);
  sim.timeline().invalidateFrom(90);  // mid-drink: the can is held, the head kept still
  for (int f : {150, 95, 60, 120, 199}) {
    sim.timeline().goTo(f);
    EXPECT_EQ(sim.frameRecord().dump(), straight[static_cast<size_t>(f)].dump()) << "frame " << f;
  }
}

}  // namespace
}  // namespace gp
