// Crowd steering's choice (crowd_steering.h): the contact time of two discs, and the heading a
// walker takes among bodies that close in on it - straight on when nothing is in the way, aside
// from an oncoming walker (to the right, as people keep), to the open side when one side is
// blocked by bodies or off the planner's floor, and standing when it is hemmed in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "agents/navigation/crowd_steering.h"

namespace gp {
namespace {

constexpr float kRad = 3.14159265f / 180.0f;

TEST(CrowdSteering, ContactTimeOfTwoDiscs) {
  // 4 m apart, closing at 2 m/s, touching at 1 m: 1.5 s.
  EXPECT_NEAR(crowdContactTime({0, 4}, {0, 2}, 1.0f, 5.0f), 1.5f, 1e-5f);
  // Moving apart, or passing 2 m to the side: never within 1 m.
  EXPECT_EQ(crowdContactTime({0, 4}, {0, -2}, 1.0f, 5.0f), 5.0f);
  EXPECT_EQ(crowdContactTime({2, 4}, {0, 2}, 1.0f, 5.0f), 5.0f);
  // Later than the horizon: the horizon.
  EXPECT_EQ(crowdContactTime({0, 40}, {0, 2}, 1.0f, 5.0f), 5.0f);
  // Already within reach: 0 when going deeper, the horizon when on the way out.
  EXPECT_EQ(crowdContactTime({0, 0.8f}, {0, 1}, 1.0f, 5.0f), 0.0f);
  EXPECT_EQ(crowdContactTime({0, 0.8f}, {0, -1}, 1.0f, 5.0f), 5.0f);
}

const std::function<bool(glm::vec2)> kNoFloor;

TEST(CrowdSteering, NothingInTheWayWalksStraightOn) {
  const std::vector<CrowdNeighbour> none;
  const CrowdChoice c = chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 1.3f}, none, {}, {}, kNoFloor);
  EXPECT_FALSE(c.stop);
  EXPECT_EQ(c.angle, 0.0f);
  EXPECT_NEAR(c.heading.y, 1.0f, 1e-6f);
  // A walker beside it going the same way is no reason to turn.
  const std::vector<CrowdNeighbour> beside = {{{1.3f, 0.2f}, {0, 1.3f}, 0.5f, true}};
  EXPECT_EQ(chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 1.3f}, beside, {}, {}, kNoFloor).angle, 0.0f);
}

TEST(CrowdSteering, AnOncomingWalkerIsPassedOnTheRight) {
  // Head on, 4 m apart: it turns (a little) rather than stopping, to its right (negative angle).
  const std::vector<CrowdNeighbour> n = {{{0, 4}, {0, -1.3f}, 0.5f, true}};
  const CrowdChoice c = chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 1.3f}, n, {}, {}, kNoFloor);
  EXPECT_FALSE(c.stop);
  EXPECT_LT(c.angle, 0.0f);
  EXPECT_GE(c.angle, -45.0f * kRad);
  // The chosen heading clears the walker for at least a second and a half (both turning).
  EXPECT_GT(c.clearTime, 1.5f);
}

TEST(CrowdSteering, TheOpenSideIsTakenWhenOneSideIsBlocked) {
  // Standing bodies ahead and to the right: the walk goes left.
  std::vector<CrowdNeighbour> n;
  for (float x : {0.0f, -1.0f, -2.0f, -3.0f}) n.push_back({{x, 1.6f}, {0, 0}, 0.5f, false});
  const CrowdChoice c = chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 1.3f}, n, {}, {}, kNoFloor);
  EXPECT_FALSE(c.stop);
  EXPECT_GT(c.angle, 0.0f);
  // The same open side, but the planner's floor ends just left of the actor: no way left either,
  // and straight on is blocked, so it turns right past the row's end or stands - never left.
  const std::function<bool(glm::vec2)> floorRight = [](glm::vec2 q) { return q.x < 0.3f; };
  const CrowdChoice w = chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 1.3f}, n, {}, {}, floorRight);
  EXPECT_TRUE(w.stop || w.angle < 0.0f);
  // A wall (a box footprint) on the left instead of the floor's end: the same.
  Footprint wall;
  wall.centre = {1.2f, 0.0f};
  wall.halfSize = {0.2f, 5.0f};
  const std::vector<Footprint> walls = {wall};
  const std::vector<glm::vec2> still = {glm::vec2(0.0f)};
  const CrowdChoice b = chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 1.3f}, n, walls, still, kNoFloor);
  EXPECT_TRUE(b.stop || b.angle < 0.0f);
}

TEST(CrowdSteering, HemmedInItStandsUnlessSomethingComesAtIt) {
  // A ring of standing bodies 1.5 m off all round: every heading runs into one within half a
  // second, and nothing comes at it, so it stands.
  auto ring = [](std::initializer_list<int> missing) {
    std::vector<CrowdNeighbour> n;
    for (int k = 0; k < 12; ++k) {
      if (std::find(missing.begin(), missing.end(), k) != missing.end()) continue;
      const float a = static_cast<float>(k) * 30.0f * kRad;
      n.push_back({{1.5f * std::sin(a), 1.5f * std::cos(a)}, {0, 0}, 0.5f, false});
    }
    return n;
  };
  EXPECT_TRUE(chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 0}, ring({}), {}, {}, kNoFloor).stop);
  // Open behind on the right (210-270 degrees): still no reason to walk backwards.
  EXPECT_TRUE(chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 0}, ring({7, 8, 9}), {}, {}, kNoFloor).stop);
  // The same, and the body ahead walks at it: it leaves through the opening.
  std::vector<CrowdNeighbour> n = ring({7, 8, 9});
  n.front().velocity = {0, -1.3f};
  const CrowdChoice g = chooseCrowdHeading({0, 0}, 0.5f, {0, 1}, 1.3f, {0, 0}, n, {}, {}, kNoFloor);
  EXPECT_FALSE(g.stop);
  EXPECT_LE(g.angle, -100.0f * kRad);
  EXPECT_GE(g.angle, -140.0f * kRad);
}

}  // namespace
}  // namespace gp
