// Walking to a far target (thesis 5.6): invoked on a can beyond reach, the actor walks to where it
// stood relative to the can in the original motion, facing the same way, and then drinks - from
// several starting places and headings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "competence_walk_util.h"

namespace gp {
namespace {

using nlohmann::json;
using namespace test::walk;

struct Start {
  glm::vec3 position;
  double yaw;  // deg
};

// Where she starts, each 2.6-3.4 m from the can: facing it, side on to it, and from the far side of
// the counter facing away from the can.
const Start kStarts[] = {
    {{0.0f, 0.0f, 0.0f}, 0.0},
    {{3.6f, 0.0f, 1.2f}, -60.0},
    {{-1.4f, 0.0f, 4.6f}, 150.0},
};

TEST(CompetenceWalk, FarCanIsWalkedToThenDrunkFromWhereverSheStarts) {
  for (const Start& s : kStarts) {
    SCOPED_TRACE("start (" + std::to_string(s.position.x) + ", " + std::to_string(s.position.z) + ") facing " + std::to_string(s.yaw));
    const WalkRun r = run("competence_walk_to.json", "anna", s.position, s.yaw);
    const int start = test::eventFrame(r.dump, "competence_start", "anna");
    ASSERT_GT(start, 15) << "the drink starts only after the walk";
    // Walking between the invocation (0.5 s) and the start.
    int walking = 0;
    for (int f = 15; f < start; ++f) {
      const json& a = r.dump[static_cast<size_t>(f)]["actors"]["anna"];
      walking += phaseOf(a) == "walking" && a["state"] == "walking";
    }
    EXPECT_GT(walking, 30) << "frames walked";
    EXPECT_GT(glm::length(r.floor[static_cast<size_t>(start)] - r.floor[0]), 2.0f);
    const Stand st = expectStoodAndDrank(r, start);
    std::printf("start (%.1f, %.1f) %.0f deg: walked %d frames; can in her frame off by %.3f m, bearing off %.1f deg; palm to can %.4f m\n",
                s.position.x, s.position.z, s.yaw, walking, st.standError, st.bearingError, st.palmToCan);
  }
}

}  // namespace
}  // namespace gp
