// The user's parameter values of a competence invocation (thesis 5.7; scene `params` and
// `contact_params`): applied when the competence starts, clamped by the designer's constraints,
// ignored for fixed parameters, unknown names an error when the scene is built.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/competence/user_params.h"
#include "agents/scene/document.h"
#include "comms/error.h"
#include "competence_test_util.h"

namespace gp {
namespace {

using nlohmann::json;
using test::repoPath;
using test::v3;

constexpr int kStart = 15;     // frame the drink starts (0.5 s at 30 fps)
constexpr int kSeeds = 24;

SceneDescription drinkScene() { return loadScene(repoPath("assets/scenes/competence_drink.json")); }
CompetenceInvocationDesc& invocation(SceneDescription& s) { return s.actors[0].competences[0]; }

// The object of the immediate look at `frame` (started there, or refused as busy), or "".
std::string immediateLook(const json& r) {
  std::string refused;
  bool shift = false;
  for (const auto& e : r["events"]) {
    if (e.value("actor", "") != "anna") continue;
    shift |= e["type"] == "attention_shift";
    if (e["type"] == "busy" && e.contains("object")) refused = e["object"];
  }
  const json& a = r["actors"]["anna"];
  if (shift && a.value("look_source", "") == "immediate" && a["focus"].is_object()) return a["focus"].value("object", "");
  return refused;
}

// Over kSeeds seeds, how many immediate looks at the can when the reach period starts.
int canLooksAtReach(const SceneDescription& s) {
  int n = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const auto d = test::runScene(s, kStart + 1, static_cast<uint64_t>(seed));
    n += immediateLook(d[kStart]) == "can1";
  }
  return n;
}

// A copy of drink.json with its motion path made absolute and `edit` applied, saved in the test's
// temporary folder.
std::string editedDrink(const char* name, void (*edit)(Competence&)) {
  Competence c = loadCompetence(repoPath("motions/competences/drink.json"));
  c.motion = repoPath("motions/drink.bvh");
  edit(c);
  const std::string path = testing::TempDir() + "/" + name;
  saveCompetence(c, path);
  return path;
}

std::string buildError(const SceneDescription& s) {
  try {
    Simulation sim(s);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// drink.json lets the user choose the reach period's look at the can anywhere in [0, 1] (standard
// 0.7): 0 gives no look in any seed, 1 a look in every seed.
TEST(CompetenceParams, UserLookProbabilityInsideTheRangeChangesTheLooks) {
  SceneDescription s = drinkScene();
  const int standard = canLooksAtReach(s);
  EXPECT_GT(standard, 0);
  EXPECT_LT(standard, kSeeds) << "the standard 0.7 misses in some seeds";
  invocation(s).contactParams["reach"]["can"]["look"] = 0.0;
  EXPECT_EQ(canLooksAtReach(s), 0);
  invocation(s).contactParams["reach"]["can"]["look"] = 1.0;
  EXPECT_EQ(canLooksAtReach(s), kSeeds);
}

// A designer's range [0.6, 0.8]: the user's 0 becomes 0.6 (the can is still looked at in some
// seeds), the user's 1 becomes 0.8 (not in every seed).
TEST(CompetenceParams, UserValueOutsideTheDesignersRangeIsClamped) {
  const std::string file = editedDrink("drink_narrow.json", [](Competence& c) {
    ParamConstraint r;
    r.min = 0.6, r.standard = 0.7, r.max = 0.8;
    c.periods[static_cast<size_t>(c.periodIndex("reach"))].contactParams["can"]["look"] = r;
  });
  SceneDescription s = drinkScene();
  invocation(s).file = file;
  invocation(s).contactParams["reach"]["can"]["look"] = 0.0;
  const Competence c = loadCompetence(file);
  EXPECT_DOUBLE_EQ(UserParams(c, invocation(s), "x", file).value(c.periodIndex("reach"), "look", "can"), 0.6);
  EXPECT_GT(canLooksAtReach(s), kSeeds / 3);
  invocation(s).contactParams["reach"]["can"]["look"] = 1.0;
  EXPECT_DOUBLE_EQ(UserParams(c, invocation(s), "x", file).value(c.periodIndex("reach"), "look", "can"), 0.8);
  EXPECT_LT(canLooksAtReach(s), kSeeds);
  // Without a designer's range the parameter's own range clamps (min_distance is in [-10, 10] m),
  // and a choice is rounded (move_eyes is -1, 0 or 1).
  invocation(s).contactParams["reach"]["friend"]["min_distance"] = 50.0;
  invocation(s).contactParams["reach"]["friend"]["move_eyes"] = 0.7;
  const UserParams u(c, invocation(s), "x", file);
  EXPECT_DOUBLE_EQ(u.value(c.periodIndex("reach"), "min_distance", "friend"), 10.0);
  EXPECT_DOUBLE_EQ(u.value(c.periodIndex("reach"), "move_eyes", "friend"), 1.0);
  // Fixed by the designer (glance 0 for the friend): the user's 1 is ignored.
  invocation(s).contactParams["reach"]["friend"]["glance"] = 1.0;
  EXPECT_DOUBLE_EQ(UserParams(c, invocation(s), "x", file).value(c.periodIndex("reach"), "glance", "friend"), 0.0);
}

// drink.json fixes `hold` at 1 for the can from the lift to the put-down: the user's 0 is ignored
// and the can is still carried to the mouth; `head_still` left free in the drink_undirected
// competence keeps the head still when the user asks.
TEST(CompetenceParams, FixedParameterIgnoresTheUserValue) {
  SceneDescription s = drinkScene();
  for (const char* p : {"lift", "drink", "put_down"}) invocation(s).contactParams[p]["can"]["hold"] = 0.0;
  const auto d = test::runScene(s, kStart + 70);
  const glm::vec3 at0 = v3(d[0]["objects"]["can1"]["position"]);
  const glm::vec3 lifted = v3(d[kStart + 69]["objects"]["can1"]["position"]);  // 2.3 s: at the mouth
  EXPECT_GT(glm::length(lifted - at0), 0.3f) << "the can was carried although the user said not to hold it";
}

TEST(CompetenceParams, FreeFlagTakesTheUserValue) {
  SceneDescription s = loadScene(repoPath("assets/scenes/competence_drink_undirected.json"));
  invocation(s).params["drink"]["head_still"] = 1.0;
  // 2.3 s to 3.3 s of the motion: drinking. Four seeds (Figure 5.17's test sees the head turn in
  // some of them when the flag is left at its default).
  for (uint64_t seed : {1, 2, 3, 4}) {
    const auto d = test::runScene(s, kStart + 100, seed);
    const int d0 = kStart + 69, d1 = kStart + 99;
    const json& h0 = d[static_cast<size_t>(d0)]["actors"]["anna"]["head"];
    for (int f = d0; f < d1; ++f) {
      const json& h = d[static_cast<size_t>(f)]["actors"]["anna"]["head"];
      ASSERT_NEAR(h["yaw"].get<double>(), h0["yaw"].get<double>(), 0.01) << "seed " << seed << " frame " << f;
    }
  }
}

TEST(CompetenceParams, UnknownNamesAreAnErrorWhenTheSceneIsBuilt) {
  const struct {
    void (*edit)(CompetenceInvocationDesc&);
    const char* expected;
  } cases[] = {
      {[](CompetenceInvocationDesc& d) { d.params["drink"]["keep_head_stil"] = 1; },
       "actors[0].competences[0].params.drink.keep_head_stil: the competence motions/competences/drink.json has no parameter 'keep_head_stil'"},
      {[](CompetenceInvocationDesc& d) { d.params["drinking"]["head_still"] = 1; },
       "actors[0].competences[0].params.drinking: the competence motions/competences/drink.json has no period 'drinking'"},
      {[](CompetenceInvocationDesc& d) { d.contactParams["reach"]["cup"]["look"] = 1; },
       "actors[0].competences[0].contact_params.reach.cup: the competence motions/competences/drink.json has no contact 'cup'"},
      {[](CompetenceInvocationDesc& d) { d.contactParams["reach"]["can"]["looks"] = 1; },
       "actors[0].competences[0].contact_params.reach.can.looks: the competence motions/competences/drink.json has no parameter 'looks'"},
      {[](CompetenceInvocationDesc& d) { d.params["reach"]["look"] = 1; },
       "actors[0].competences[0].params.reach.look: 'look' is a per-contact parameter"},
      {[](CompetenceInvocationDesc& d) { d.contactParams["reach"]["can"]["head_still"] = 1; },
       "actors[0].competences[0].contact_params.reach.can.head_still: 'head_still' is not per contact"},
  };
  for (const auto& c : cases) {
    SceneDescription s = drinkScene();
    c.edit(invocation(s));
    const std::string e = buildError(s);
    EXPECT_NE(e.find(c.expected), std::string::npos) << e;
  }
  // The second actor's invocation is named by its own index.
  SceneDescription s = drinkScene();
  s.actors[1].competences.push_back(invocation(s));
  s.actors[1].competences[0].contacts.erase("friend");
  s.actors[1].competences[0].params["rest"]["face_forwards"] = 1;
  EXPECT_NE(buildError(s).find("actors[1].competences[0].params.rest.face_forwards:"), std::string::npos) << buildError(s);
}

// Opened from its file (as simulate, render and view open a scene), the error names the scene file,
// then the JSON path in it and the competence file: all three a user needs to find the mistake.
TEST(CompetenceParams, UnknownNameErrorNamesTheSceneFile) {
  SceneDescription s = drinkScene();
  invocation(s).params["drink"]["keep_head_stil"] = 1;
  const std::string path = testing::TempDir() + "/competence_params_bad_name.json";
  saveScene(s, path);
  std::string e;
  try {
    Document::open(path);
  } catch (const Error& err) {
    e = err.what();
  }
  EXPECT_EQ(e.rfind(path + ": actors[0].competences[0].params.drink.keep_head_stil: the competence motions/competences/drink.json has no parameter 'keep_head_stil'", 0), 0u) << e;
  // Without the bad name the same file opens.
  invocation(s).params.clear();
  saveScene(s, path);
  EXPECT_NO_THROW(Document::open(path));
}

}  // namespace
}  // namespace gp
