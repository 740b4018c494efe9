// SpatialGrid's queries against a scan of every object: within, inCone and inStrip report exactly
// the objects their definitions name, each once, in grids with small, large and too-large-to-file
// footprints, after objects have moved and been removed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "agents/random.h"
#include "world/spatial_grid.h"

namespace gp {
namespace {

struct Item {
  glm::vec2 c;
  float r;
  bool present;
};

// Deterministic uniform in [lo, hi) for draw k of stream s.
float draw(uint64_t s, uint64_t k, float lo, float hi) {
  return lo + (hi - lo) * static_cast<float>(unitDouble(mix64(s * 1000003u + k)));
}

// The cone's definition (the footprint circle within the half angle), as inCone documents it.
bool inConeDef(const Item& it, glm::vec2 p, glm::vec2 dir, float halfDeg, float r) {
  const glm::vec2 d = it.c - p;
  const float dist = glm::length(d);
  if (dist > r + it.r) return false;
  if (dist <= it.r) return true;
  const float angle = std::acos(std::clamp(glm::dot(d, dir) / dist, -1.0f, 1.0f));
  return angle - std::asin(std::min(1.0f, it.r / dist)) <= glm::radians(halfDeg) + 1e-6f;
}

bool inStripDef(const Item& it, glm::vec2 p, glm::vec2 dir, float length, float halfWidth) {
  const glm::vec2 d = it.c - p, left(-dir.y, dir.x);
  const float w = 2 * it.r + 0.01f, a = glm::dot(d, dir), b = glm::dot(d, left);
  return a >= -w && a <= length + w && std::fabs(b) <= halfWidth + w;
}

class GridFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    // 600 objects over 60 x 60 m: most small (trees, people), some large (buildings), two too big
    // to file in cells (a 200 m ground slab, a 90 m wall).
    for (uint64_t i = 0; i < 600; ++i) {
      Item it{{draw(1, i, -30, 30), draw(2, i, -30, 30)}, draw(3, i, 0.0f, 0.6f), true};
      if (i % 37 == 0) it.r = draw(4, i, 2, 8);
      if (i == 100) it.r = 200;
      if (i == 200) it.r = 90;
      items.push_back(it);
      grid.update(static_cast<uint32_t>(i), it.c, it.r);
    }
    // Move a third of them and remove a tenth: the grid must follow.
    for (uint64_t i = 0; i < 600; i += 3) {
      items[i].c += glm::vec2(draw(5, i, -4, 4), draw(6, i, -4, 4));
      grid.update(static_cast<uint32_t>(i), items[i].c, items[i].r);
    }
    for (uint64_t i = 5; i < 600; i += 10) {
      items[i].present = false;
      grid.remove(static_cast<uint32_t>(i));
    }
  }
  std::vector<Item> items;
  SpatialGrid grid{2.0f};
};

std::vector<uint32_t> sorted(std::vector<uint32_t> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST_F(GridFixture, WithinConeAndStripReportExactlyTheirObjectsOnce) {
  int stripHits = 0, coneHits = 0;
  for (uint64_t q = 0; q < 300; ++q) {
    const glm::vec2 p(draw(10, q, -35, 35), draw(11, q, -35, 35));
    const float yaw = draw(12, q, 0, 6.2831853f);
    const glm::vec2 dir(std::sin(yaw), std::cos(yaw));
    const float r = draw(13, q, 0.5f, 20), half = draw(14, q, 5, 180), length = draw(15, q, 0, 15),
                width = draw(16, q, 0, 2);
    std::vector<uint32_t> within, cone, strip, wantWithin, wantCone, wantStrip;
    grid.within(p, r, [&](uint32_t id) { within.push_back(id); });
    grid.inCone(p, dir, half, r, [&](uint32_t id) { cone.push_back(id); });
    grid.inStrip(p, dir, length, width, half, r, [&](uint32_t id) { strip.push_back(id); });
    for (uint32_t i = 0; i < items.size(); ++i) {
      const Item& it = items[i];
      if (!it.present) continue;
      if (glm::length(it.c - p) <= r + it.r) wantWithin.push_back(i);
      if (inConeDef(it, p, dir, half, r)) wantCone.push_back(i);
      if (inConeDef(it, p, dir, half, r) && inStripDef(it, p, dir, length, width)) wantStrip.push_back(i);
    }
    // Each once.
    EXPECT_EQ(std::set<uint32_t>(within.begin(), within.end()).size(), within.size());
    EXPECT_EQ(std::set<uint32_t>(strip.begin(), strip.end()).size(), strip.size());
    EXPECT_EQ(sorted(within), wantWithin) << "query " << q;
    EXPECT_EQ(sorted(cone), wantCone) << "query " << q;
    EXPECT_EQ(sorted(strip), wantStrip) << "query " << q;
    // The strip is a subset of the cone.
    for (uint32_t id : strip) EXPECT_NE(std::find(cone.begin(), cone.end(), id), cone.end());
    stripHits += static_cast<int>(strip.size());
    coneHits += static_cast<int>(cone.size());
  }
  // The queries are not vacuous: the strips find objects, and fewer than the cones.
  EXPECT_GT(stripHits, 300);
  EXPECT_LT(stripHits, coneHits);
}

// The same check on finer grids and smaller queries, where an object's cells are often cut by the
// query's box (the cone's culling of cells behind the apex must still find it).
TEST_F(GridFixture, ConeAndStripHoldOnFinerGridsWithSmallQueries) {
  for (float cellSize : {1.0f, 0.5f}) {
    SpatialGrid g(cellSize);
    for (uint32_t i = 0; i < items.size(); ++i)
      if (items[i].present) g.update(i, items[i].c, items[i].r);
    for (uint64_t q = 0; q < 2000; ++q) {
      const glm::vec2 p(draw(20, q, -35, 35), draw(21, q, -35, 35));
      const float yaw = draw(22, q, 0, 6.2831853f);
      const glm::vec2 dir(std::sin(yaw), std::cos(yaw));
      const float r = draw(23, q, 0.2f, 4), half = draw(24, q, 5, 95), length = draw(25, q, 0, 5), width = draw(26, q, 0, 1);
      std::vector<uint32_t> cone, strip, wantCone, wantStrip;
      g.inCone(p, dir, half, r, [&](uint32_t id) { cone.push_back(id); });
      g.inStrip(p, dir, length, width, half, r, [&](uint32_t id) { strip.push_back(id); });
      for (uint32_t i = 0; i < items.size(); ++i) {
        if (!items[i].present || !inConeDef(items[i], p, dir, half, r)) continue;
        wantCone.push_back(i);
        if (inStripDef(items[i], p, dir, length, width)) wantStrip.push_back(i);
      }
      ASSERT_EQ(sorted(cone), wantCone) << "cell " << cellSize << " query " << q;
      ASSERT_EQ(sorted(strip), wantStrip) << "cell " << cellSize << " query " << q;
    }
  }
}

// An object whose only cells inside the query's box lie behind the apex's line, reaching into the
// cone beyond the box (a case a review found; the box's last row towards the direction is always
// looked in).
TEST(SpatialGrid, TheConeFindsAnObjectWhoseCellsInItsBoxAreAllBehind) {
  SpatialGrid g(1.0f);
  g.update(0, {1.579f, -1.001f}, 1.0f);
  g.update(1, {20.5f, 20.5f}, 1.0f);  // occupied cells enough for the box to be walked cell by cell
  const glm::vec2 p(-2.001f, 0.749f), dir = glm::normalize(glm::vec2(0.2f, 0.9798f));
  const Item it{{1.579f, -1.001f}, 1.0f, true};
  ASSERT_TRUE(inConeDef(it, p, dir, 90.0f, 3.0f));
  std::vector<uint32_t> got;
  g.inCone(p, dir, 90.0f, 3.0f, [&](uint32_t id) { got.push_back(id); });
  EXPECT_EQ(got, std::vector<uint32_t>{0});
}

TEST_F(GridFixture, TheStripReachesAnObjectWhoseCentreCellIsFarFromTheApex) {
  // A large footprint whose centre lies off the strip's first metres but within its widened side:
  // found (it is filed in many cells; the one of its centre is visited).
  SpatialGrid g(2.0f);
  g.update(0, {3.0f, 10.0f}, 2.5f);  // 3 m to the side, 10 m ahead
  g.update(1, {9.0f, 10.0f}, 0.3f);  // 9 m to the side: off the strip
  std::vector<uint32_t> got;
  g.inStrip({0, 0}, {0, 1}, 12.0f, 0.5f, 90.0f, 12.0f, [&](uint32_t id) { got.push_back(id); });
  EXPECT_EQ(got, std::vector<uint32_t>{0});
}


// A world near the dense rectangle's size cap (about 560 x 600 cells) whose walkers keep stepping
// past its edge: the rectangle grows by less room than usual instead of being rebuilt at each
// step, and every query still reports exactly what a scan of the objects gives.
TEST(SpatialGrid, WalkersLeavingAWorldNearTheSizeCapAreStillFound) {
  SpatialGrid grid(1.0f);
  std::vector<Item> items;
  for (uint64_t i = 0; i < 400; ++i) {
    Item it{{draw(11, i, -270, 280), draw(12, i, -290, 300)}, 0.3f, true};
    items.push_back(it);
    grid.update(static_cast<uint32_t>(i), it.c, it.r);
  }
  for (int step = 0; step < 60; ++step) {
    for (uint64_t i = 0; i < 400; i += 7) {  // every seventh walks east, out of the first rectangle
      items[i].c.x += 1.5f;
      grid.update(static_cast<uint32_t>(i), items[i].c, items[i].r);
    }
    for (uint64_t q = 0; q < 6; ++q) {
      const glm::vec2 p{draw(13, static_cast<uint64_t>(step) * 6 + q, -280, 380), draw(14, static_cast<uint64_t>(step) * 6 + q, -300, 310)};
      std::vector<uint32_t> got, want;
      grid.within(p, 40.0f, [&](uint32_t id) { got.push_back(id); });
      for (uint32_t id = 0; id < items.size(); ++id)
        if (glm::length(items[id].c - p) <= 40.0f + items[id].r) want.push_back(id);
      ASSERT_EQ(sorted(got), want) << "step " << step << " query " << q;
    }
  }
}

}  // namespace
}  // namespace gp
