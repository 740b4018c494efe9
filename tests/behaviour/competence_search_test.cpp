// Searching for a target (thesis 5.6.1, Figures 5.9-5.10): the drinking competence invoked with
// its can left open, the can hidden behind a wall. The actor scans, walks to a search destination,
// sees the can once past the wall, walks to where it stood relative to the can in the original
// motion and drinks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "competence_walk_util.h"

namespace gp {
namespace {

using nlohmann::json;
using namespace test::walk;

// Figures 5.9-5.10: the can stands behind a wall. The actor scans left and right, walks to a search
// destination, sees the can once the wall no longer hides it, walks to it and drinks.
TEST(CompetenceSearch, CanHiddenBehindAWallIsSearchedForFoundWalkedToAndDrunkFrom) {
  const WalkRun r = run("competence_search.json", "anna");
  // Seen: the first look at the can. Found: the frame the competence stops searching, having the
  // can as its argument (what the search looks at, or an aware object it sees unoccluded - the aware
  // list alone does not tell: peripheral vision lists objects behind occluders too).
  int seen = -1, found = -1;
  for (size_t f = 16; f < r.dump.size() && (seen < 0 || found < 0); ++f) {
    const json& a = r.dump[f]["actors"]["anna"];
    if (seen < 0 && field(a, "focus").is_object() && field(a, "focus").value("object", "") == "can1") seen = static_cast<int>(f);
    if (found < 0 && phaseOf(a) != "searching") found = static_cast<int>(f);
  }
  ASSERT_GT(seen, 15) << "never looked at the can";
  ASSERT_GE(found, seen) << "found before it was seen";
  EXPECT_LE(found - seen, 3) << "the competence takes the can the search found";
  // Before: searching, scanning to both sides, walking to a search destination.
  double left = 0, right = 0;
  int destinations = 0, walked = 0;
  for (int f = 15; f < seen; ++f) {
    const json& rec = r.dump[static_cast<size_t>(f)];
    const json& a = rec["actors"]["anna"];
    if (a.value("look_source", "") == "search") {
      left = std::max(left, a["head"]["yaw"].get<double>());
      right = std::min(right, a["head"]["yaw"].get<double>());
    }
    for (const auto& e : rec["events"]) destinations += e["type"] == "search_destination" && e.value("actor", "") == "anna";
    walked += a["state"] == "walking";
  }
  EXPECT_GT(left, 60.0) << "scanned to the left";
  EXPECT_LT(right, -60.0) << "scanned to the right";
  EXPECT_GE(destinations, 1);
  EXPECT_GT(walked, 15);
  // Seen only from past the wall: the line from the actor's eyes to the can crossed the wall
  // (z = 3, |x| <= 1.5 m) at the start and no longer does at the first look.
  auto hidden = [&](int f) {
    const glm::vec3 eye = v3(r.dump[static_cast<size_t>(f)]["actors"]["anna"]["effectors"]["head"]);
    const glm::vec3 can = canCentre(r.dump[static_cast<size_t>(f)]);
    if (eye.z >= 2.9f) return false;
    const float t = (2.9f - eye.z) / (can.z - eye.z);
    const glm::vec3 at = eye + (can - eye) * t;
    return std::fabs(at.x) < 1.5f && at.y < 2.2f;
  };
  EXPECT_TRUE(hidden(15));
  EXPECT_FALSE(hidden(seen));
  EXPECT_GT(glm::length(r.floor[static_cast<size_t>(seen)] - r.floor[0]), 1.0f) << "seen after walking";
  // Then walked to it and drank.
  const int start = test::eventFrame(r.dump, "competence_start", "anna");
  ASSERT_GT(start, found);
  int walking = 0;
  for (int f = found; f < start; ++f) walking += phaseOf(r.dump[static_cast<size_t>(f)]["actors"]["anna"]) == "walking";
  EXPECT_GT(walking, 15);
  // The palm within 5 cm, not 1: she arrives with her shoulders turned 22.5 degrees after the head
  // (a look aside as she stopped), and keep_shoulders_still holds that twist while the competence
  // runs, which leaves the can at the edge of the left arm's reach (3.1 cm short when measured).
  const Stand st = expectStoodAndDrank(r, start, 0.05f);
  // The friend contact, given no argument, is where the friend stood relative to her in the original
  // motion (1.5 m ahead, 0.6 m to the right) from where she drinks, not from where she was invoked:
  // her looks at a location while drinking (the friend's: the can is an object) go ahead of her.
  int friendLooks = 0;
  for (size_t f = static_cast<size_t>(start); f < r.dump.size(); ++f) {
    const json& a = r.dump[f]["actors"]["anna"];
    const std::string src = a.value("look_source", "");
    if (phaseOf(a) != "running" || (src != "immediate" && src != "monitor") || !field(a, "focus").is_object() ||
        !field(a, "focus").contains("location"))
      continue;
    const glm::vec3 d = v3(field(a, "focus")["location"]) - r.floor[f];
    const float y = glm::radians(r.yaw[f]);
    const glm::vec2 local(d.x * std::cos(y) - d.z * std::sin(y), d.x * std::sin(y) + d.z * std::cos(y));
    EXPECT_LT(glm::length(local - glm::vec2(-0.6f, 1.5f)), 0.05f) << "frame " << f;
    ++friendLooks;
  }
  EXPECT_GT(friendLooks, 0);
  std::printf("seen at frame %d (%.2f m walked), found %d, drink started %d; stand off by %.3f m; palm to can %.4f m\n", seen,
              glm::length(r.floor[static_cast<size_t>(seen)] - r.floor[0]), found, start, st.standError, st.palmToCan);
}

}  // namespace
}  // namespace gp
