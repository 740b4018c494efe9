// SteerSuite's edited Mersenne Twister and the expansion of random regions: placements must match
// the values SteerSuite's own reader produces (shared/steersuite/README.md §4).
#include <gtest/gtest.h>

#include <random>

#include "steersuite_common.h"
#include "world/steersuite/steersuite_random.h"
#include "world/steersuite/steersuite_reader.h"

using namespace gp::steersuite;

TEST(SteersuiteRandom, FirstOutputsAfterSeedingWithTwoMatchSteerSuite) {
  MTRand r(2);
  EXPECT_EQ(r.randInt(), 2437592789u);
  EXPECT_EQ(r.randInt(), 794921487u);
  EXPECT_EQ(r.randInt(), 4168414096u);
  // It is not the stock generator: std::mt19937 seeded with 2 starts differently.
  std::mt19937 stock(2);
  EXPECT_EQ(stock(), 1872583848u);
  // Re-seeding restarts the sequence; rand(n) spans [0, n].
  r.seed(2);
  EXPECT_EQ(r.randInt(), 2437592789u);
  r.seed(2);
  EXPECT_DOUBLE_EQ(r.rand(10.0), 10.0 * 2437592789.0 / 4294967295.0);
}

TEST(SteersuiteRandom, OutputsPastTheFirstReloadStayInRange) {
  // 624 outputs use one block of state; the next ones come from a second twist.
  MTRand r(2);
  uint32_t a = 0, b = 0;
  for (int i = 0; i < 624; ++i) a ^= r.randInt();
  for (int i = 0; i < 624; ++i) b ^= r.randInt();
  EXPECT_NE(a, b);
}

namespace {

struct Reference {
  const char* file;
  size_t lastIndex;
  glm::vec2 firstPos, firstDir, lastPos, lastDir;
};

// SteerSuite's own reader's placements: x, z and heading (hx, hz), from the README.
const Reference kReference[] = {
    {"random.xml", 3999, {13.171532f, -61.408993f}, {0.982911f, -0.184081f}, {13.325279f, -58.977528f}, {0.929159f, 0.369682f}},
    {"bottleneck-evacuation.xml", 199, {60.958057f, -24.878515f}, {0.982911f, -0.184081f}, {31.999809f, 4.409607f}, {-0.997528f, -0.070272f}},
    {"hallway-twoway-2.xml", 799, {-2.287315f, -4.093933f}, {1.0f, 0.0f}, {-43.809326f, 4.185837f}, {-1.0f, 0.0f}},
    {"forest.xml", 499, {61.797592f, -90.113770f}, {0.749349f, -0.662176f}, {-73.091629f, -30.956184f}, {-0.270082f, 0.962837f}},
};

void expectNear(glm::vec2 got, glm::vec2 want, const char* what) {
  EXPECT_NEAR(got.x, want.x, 1e-4) << what;
  EXPECT_NEAR(got.y, want.y, 1e-4) << what;
}

}  // namespace

TEST(SteersuiteRandom, PlacementsMatchSteerSuitesReader) {
  for (const Reference& ref : kReference) {
    SCOPED_TRACE(ref.file);
    const ExpandedCase x = expandTestCase(readTestCase(gp_test::steersuiteCase(ref.file)));
    ASSERT_EQ(x.agents.size(), ref.lastIndex + 1);
    size_t first = 0;
    while (first < x.agents.size() && !x.agents[first].fromRandom) ++first;
    ASSERT_LT(first, x.agents.size());
    const Agent& a = x.agents[first];
    const Agent& z = x.agents[ref.lastIndex];
    EXPECT_TRUE(z.fromRandom);
    expectNear({a.position.x, a.position.z}, ref.firstPos, "first position");
    expectNear({a.direction.x, a.direction.z}, ref.firstDir, "first heading");
    expectNear({z.position.x, z.position.z}, ref.lastPos, "last position");
    expectNear({z.direction.x, z.direction.z}, ref.lastDir, "last heading");
    EXPECT_EQ(a.position.y, 0.0f);
  }
}

TEST(SteersuiteRandom, ForestFirstRegionBoxAndItsQuirks) {
  const ExpandedCase x = expandTestCase(readTestCase(gp_test::steersuiteCase("forest.xml")));
  ASSERT_EQ(x.obstacles.size(), 700u);
  // Fixed walls come first, then the region's boxes.
  for (size_t i = 0; i < 4; ++i) EXPECT_FALSE(x.obstacles[i].fromRegion);
  const Obstacle& box = x.obstacles[4];
  EXPECT_TRUE(box.fromRegion);
  EXPECT_NEAR(box.bounds.xmin, 12.886869, 1e-4);
  EXPECT_NEAR(box.bounds.xmax, 13.866869, 1e-4);
  EXPECT_NEAR(box.bounds.zmin, -62.856342, 1e-4);
  EXPECT_NEAR(box.bounds.zmax, -61.876339, 1e-4);
  EXPECT_FLOAT_EQ(box.bounds.ymin, 0);
  EXPECT_FLOAT_EQ(box.bounds.ymax, 1);
  // Only the latest box of a region is checked, so region boxes overlap one another (the README
  // reports 21 overlapping pairs from SteerSuite's reader) and agents start inside trees (39).
  int boxPairs = 0;
  for (size_t i = 4; i < x.obstacles.size(); ++i)
    for (size_t j = i + 1; j < x.obstacles.size(); ++j) {
      const Bounds& a = x.obstacles[i].bounds;
      const Bounds& b = x.obstacles[j].bounds;
      if (a.xmin < b.xmax && b.xmin < a.xmax && a.zmin < b.zmax && b.zmin < a.zmax) ++boxPairs;
    }
  EXPECT_EQ(boxPairs, 21);
  int agentTree = 0, agentAgent = 0;
  for (size_t i = 0; i < x.agents.size(); ++i) {
    const glm::vec2 p{x.agents[i].position.x, x.agents[i].position.z};
    for (size_t j = 4; j < x.obstacles.size(); ++j)
      if (obstacleOverlaps(x.obstacles[j], p, x.agents[i].radius)) ++agentTree;
    for (size_t j = i + 1; j < x.agents.size(); ++j)
      if (glm::length(p - glm::vec2(x.agents[j].position.x, x.agents[j].position.z)) < x.agents[i].radius + x.agents[j].radius) ++agentAgent;
  }
  EXPECT_EQ(agentTree, 39);
  EXPECT_EQ(agentAgent, 0);
}

TEST(SteersuiteRandom, RandomGoalsResolveToFreePointsInTheDefaultGrid) {
  ExpandedCase x = expandTestCase(readTestCase(gp_test::steersuiteCase("forest.xml")));
  resolveRandomGoals(x);
  for (const Agent& a : x.agents)
    for (const Goal& g : a.goals) {
      ASSERT_FALSE(g.targetIsRandom);
      EXPECT_GE(g.targetLocation.x, -99.0f);
      EXPECT_LE(g.targetLocation.x, 99.0f);
      for (const Obstacle& o : x.obstacles) ASSERT_FALSE(obstacleOverlaps(o, {g.targetLocation.x, g.targetLocation.z}, 1.0f));
    }
}

TEST(SteersuiteRandom, RegionsExpandInsideTheirBoundsEvenWithADegenerateWorld) {
  // worldBounds of zero extent: SteerSuite's grid is meaningless there; ours holds nothing, so
  // placement still terminates and every agent lands inside its region.
  const std::string xml =
      "<SteerBenchTestCase><header><version>1.0</version><worldBounds><xmin>0</xmin><xmax>0</xmax><ymin>0</ymin><ymax>0</ymax>"
      "<zmin>0</zmin><zmax>0</zmax></worldBounds></header>"
      "<agentRegion><numAgents>50</numAgents><regionBounds><xmin>-5</xmin><xmax>5</xmax><ymin>0</ymin><ymax>0</ymax><zmin>2</zmin><zmax>8</zmax></regionBounds>"
      "<initialConditions><radius>0.5</radius><speed>0</speed><direction><random>true</random></direction></initialConditions>"
      "<goalSequence><seekStaticTarget><targetLocation><x>0</x><y>0</y><z>0</z></targetLocation><desiredSpeed>1.3</desiredSpeed></seekStaticTarget></goalSequence>"
      "</agentRegion></SteerBenchTestCase>";
  const ExpandedCase x = expandTestCase(parseTestCase(xml, "degenerate.xml"));
  ASSERT_EQ(x.agents.size(), 50u);
  for (const Agent& a : x.agents) {
    EXPECT_GE(a.position.x, -4.5f);
    EXPECT_LE(a.position.x, 4.5f);
    EXPECT_GE(a.position.z, 2.5f);
    EXPECT_LE(a.position.z, 7.5f);
    EXPECT_NEAR(glm::length(glm::vec2(a.direction.x, a.direction.z)), 1.0f, 1e-5);
  }
}
