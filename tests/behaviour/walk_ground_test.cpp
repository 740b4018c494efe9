// Ground (thesis 6.2.1, Figure 6.1): which foot is planted.
#include <gtest/gtest.h>

#include <vector>

#include "agents/walking/ground.h"

namespace gp {
namespace {

TEST(WalkGround, ClearlyLowerFootIsPlantedWhateverItsSpeed) {
  Ground g;
  g.reset(1);
  // Left 5 cm lower than right, even though it moves forwards and the right backwards.
  EXPECT_EQ(g.choose({0.00f, 0.5f}, {0.05f, -0.5f}), 0);
  EXPECT_EQ(g.choose({0.05f, -0.5f}, {0.00f, 0.5f}), 1);
}

TEST(WalkGround, CloseHeightsPickTheFootMovingBackwardsFastest) {
  Ground g;
  g.reset(0);
  EXPECT_EQ(g.choose({0.00f, 0.2f}, {0.01f, -0.6f}), 1);   // right moving back
  EXPECT_EQ(g.choose({0.00f, 0.9f}, {0.01f, 0.3f}), 1);    // both forward: the slower one
  EXPECT_EQ(g.choose({0.01f, -0.9f}, {0.00f, -0.3f}), 0);  // both back: the faster one
}

TEST(WalkGround, NeitherMovingKeepsTheLastPlantedFoot) {
  Ground g;
  g.reset(1);
  EXPECT_EQ(g.choose({0.0f, 0.001f}, {0.005f, -0.001f}), 1);
  g.reset(0);
  EXPECT_EQ(g.choose({0.0f, 0.001f}, {0.005f, -0.001f}), 0);
}

TEST(WalkGround, ThresholdsScaleWithLegLength) {
  // A 3 cm difference is "clearly lower" for a 0.3 m leg (threshold 1.2 cm) but not for 0.86 m
  // (3.4 cm), where the velocities decide.
  GroundParams small;
  small.legLength = 0.3f;
  Ground a(small), b;
  a.reset(0);
  b.reset(0);
  EXPECT_EQ(a.choose({0.03f, -1.0f}, {0.0f, 1.0f}), 1);
  EXPECT_EQ(b.choose({0.03f, -1.0f}, {0.0f, 1.0f}), 0);
}

// The stance filter is in seconds: the same motion sampled at 30 and 240 fps switches at the same time.
TEST(WalkGround, MinimumStanceIsInSecondsNotFrames) {
  for (float fps : {30.0f, 240.0f}) {
    Ground g;
    g.reset(0);
    const float dt = 1.0f / fps;
    float firstSwitch = -1, secondSwitch = -1;
    for (int i = 1; i < static_cast<int>(0.6f * fps); ++i) {
      const float t = static_cast<float>(i) * dt;
      // The left foot moves back throughout, but from 0.1 s to 0.15 s the right is clearly lower.
      const bool rightLow = t >= 0.1f && t < 0.15f;
      const GroundFoot l{rightLow ? 0.1f : 0.0f, -0.5f}, r{0.0f, 0.5f};
      const int before = g.planted();
      const int now = g.update(l, r, dt);
      if (now != before && firstSwitch < 0) {
        firstSwitch = t;
      } else if (now != before && secondSwitch < 0) {
        secondSwitch = t;
      }
    }
    SCOPED_TRACE(fps);
    // The right takes over at 0.1 s and keeps the floor for the 0.12 s minimum stance although the
    // velocities point to the left from 0.15 s; the left takes it back at 0.22 s.
    EXPECT_NEAR(firstSwitch, 0.1f, 1.01f / fps);
    EXPECT_NEAR(secondSwitch, 0.22f, 1.01f / fps);
  }
}

TEST(WalkGround, StateRoundTrips) {
  Ground g;
  g.reset(1);
  g.update({0.0f, -1.0f}, {0.1f, 1.0f}, 0.05f);
  std::vector<uint8_t> blob;
  StateWriter w(blob);
  g.save(w);
  w.finish();
  Ground h;
  StateReader r(blob.data(), blob.size());
  h.load(r);
  EXPECT_TRUE(r.atEnd());
  EXPECT_EQ(h.planted(), g.planted());
  // Same decision history: the blip back is refused by both (stance too short).
  EXPECT_EQ(h.update({0.1f, 1.0f}, {0.0f, -1.0f}, 0.01f), g.update({0.1f, 1.0f}, {0.0f, -1.0f}, 0.01f));
}

}  // namespace
}  // namespace gp
