// The timeline's transport, without a window.
#include <gtest/gtest.h>

#include "gui/playback.h"

namespace gp::gui {
namespace {

TEST(Playback, PlaysAtTheSceneRateAndLoops) {
  Playback p(10, 25.0);
  p.play();
  EXPECT_TRUE(p.advance(0.04, 10));  // one frame period
  EXPECT_EQ(p.frame(), 1);
  EXPECT_FALSE(p.advance(0.02, 10));  // half a period: not yet
  EXPECT_TRUE(p.advance(0.02, 10));
  EXPECT_EQ(p.frame(), 2);
  for (int i = 0; i < 8; ++i) p.advance(0.04, 10);
  EXPECT_EQ(p.frame(), 0);  // 10 frames later, wrapped round
  EXPECT_TRUE(p.playing());
}

TEST(Playback, WithoutLoopStopsOnTheLastFrameAndPlayRestarts) {
  Playback p(5, 10.0);
  p.loop = false;
  p.play();
  for (int i = 0; i < 20; ++i) p.advance(0.1, 5);
  EXPECT_EQ(p.frame(), 4);
  EXPECT_FALSE(p.playing());
  p.play();
  EXPECT_EQ(p.frame(), 0);
}

TEST(Playback, WaitsAtTheEdgeOfTheComputedRange) {
  Playback p(100, 25.0);
  p.play();
  for (int i = 0; i < 30; ++i) p.advance(0.04, 10);
  EXPECT_EQ(p.frame(), 9);  // frames 0..9 are ready
  EXPECT_TRUE(p.waiting());
  EXPECT_TRUE(p.advance(0.04, 11));  // one more frame computed
  EXPECT_EQ(p.frame(), 10);
}

TEST(Playback, StepPausesAndScrubClamps) {
  Playback p(50, 25.0);
  p.play();
  p.step(3);
  EXPECT_FALSE(p.playing());
  EXPECT_EQ(p.frame(), 3);
  p.step(-10);
  EXPECT_EQ(p.frame(), 0);
  p.seek(1000);
  EXPECT_EQ(p.frame(), 49);
  p.setFrameCount(20);
  EXPECT_EQ(p.frame(), 19);
  EXPECT_FALSE(p.advance(1.0, 20));  // paused: time does not move the frame
}

TEST(Playback, LongStallDoesNotRaceAhead) {
  Playback p(1000, 25.0);
  p.play();
  p.advance(5.0, 1000);  // the window was dragged for five seconds
  EXPECT_LE(p.frame(), 7);  // at most a quarter second's worth
}

}  // namespace
}  // namespace gp::gui
