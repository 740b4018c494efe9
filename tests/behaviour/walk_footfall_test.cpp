// Footfall detection on the project's walk and the shared captures (thesis 6.2.1: any walking clip,
// no annotation). The captures come from GEPPETTO_SHARED/mocap; absent, the tests skip.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/walking/footfall_detector.h"
#include "walk_test_util.h"

namespace gp {
namespace {
using walktest::kWalks;

// Step periods SOURCES.md / docs/mannequin.md give (seconds).
float referenceStepPeriod(const std::string& n) {
  if (n == "walk.bvh") return 0.5f;
  if (n == "02_01") return 0.55f;
  if (n == "12_03") return 0.675f;
  if (n == "02_02") return 0.49f;
  if (n == "sfu") return 0.575f;
  return 0.55f;  // bandai
}

TEST(WalkFootfalls, StepsAlternateAndMatchTheReferenceCountAndPeriod) {
  int tested = 0;
  for (const auto& wf : kWalks) {
    auto clip = walktest::walkClip(wf);
    if (!clip) continue;
    ++tested;
    SCOPED_TRACE(wf.name);
    StraightenOptions so;
    so.startTime = wf.startTime;
    const auto w = StraightenedWalk::fromClip(*clip, so);
    const auto r = detectFootfalls(w, GroundParams{0.0f});
    ASSERT_GE(r.footfalls.size(), 3u);
    EXPECT_LE(std::abs(static_cast<int>(r.footfalls.size()) - wf.referenceSwaps), 1);
    for (size_t i = 1; i < r.footfalls.size(); ++i) {
      EXPECT_NE(r.footfalls[i].foot, r.footfalls[i - 1].foot) << "footfall " << i;
      // Interior intervals are steps: within 15 % of the reference step period.
      if (i + 1 < r.footfalls.size()) {
        EXPECT_NEAR(r.footfalls[i].time - r.footfalls[i - 1].time, referenceStepPeriod(wf.name),
                    0.15f * referenceStepPeriod(wf.name));
      }
    }
    // The planted foot really is the one on the floor: during each foot's detected stance its
    // toe moves back relative to the body (on average), while the swinging foot moves forward.
    double back = 0, fwd = 0;
    for (int i = 1; i < w.frameCount(); ++i) {
      const int p = r.planted[static_cast<size_t>(i)];
      back += w.foot(p, i).toe.z - w.foot(p, i - 1).toe.z;
      fwd += w.foot(1 - p, i).toe.z - w.foot(1 - p, i - 1).toe.z;
    }
    EXPECT_LT(back, 0.0);
    EXPECT_GT(fwd, 0.0);
  }
  if (tested < 2) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent (only the project's walk was tested)";
}

// 02_01 stance starts from SOURCES.md (file frames, 120 fps): left 12, 149, 279; right 81, 214.
TEST(WalkFootfalls, CapturedFootfallTimesMatchTheMeasuredStances) {
  auto clip = walktest::walkClip(kWalks[1]);
  if (!clip) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent";
  StraightenOptions so;
  so.startTime = kWalks[1].startTime;
  const auto r = detectFootfalls(StraightenedWalk::fromClip(*clip, so), GroundParams{0.0f});
  const int frames[5] = {12, 81, 149, 214, 279};
  const int feet[5] = {0, 1, 0, 1, 0};
  ASSERT_GE(r.footfalls.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(r.footfalls[static_cast<size_t>(k)].foot, feet[k]);
    EXPECT_NEAR(r.footfalls[static_cast<size_t>(k)].time, static_cast<float>(frames[k] - 1) / 120.0f, 0.05f);
  }
}

// The project's walk: 0.5 s steps, 1 m/s, 0.5 m steps (docs/mannequin.md), straight along +z.
TEST(WalkFootfalls, ProjectWalkCycleMeasuresItsAuthoredGait) {
  const auto& c = walktest::walkCycle(kWalks[0]);
  EXPECT_NEAR(c.period(), 1.0f, 0.02f);
  EXPECT_NEAR(c.stepPeriod(0), 0.5f, 0.02f);
  EXPECT_NEAR(c.stepLength(), 0.5f, 0.01f);
  EXPECT_NEAR(c.speed(), 1.0f, 0.02f);
  EXPECT_NEAR(c.clipSpeed(), 1.0f, 0.02f);
  EXPECT_NEAR(c.floorY(), -0.97f, 0.01f);
}

// The cycle's Ground speed (what the generator will walk at) is within 15 % of the clip's own
// pelvis speed, and of SOURCES.md's figure scaled to the mannequin's size.
TEST(WalkFootfalls, CycleSpeedMatchesTheClipsOwnSpeed) {
  int tested = 0;
  for (const auto& wf : kWalks) {
    RetargetReport rep;
    auto clip = walktest::walkClip(wf, &rep);
    if (!clip) continue;
    ++tested;
    SCOPED_TRACE(wf.name);
    const auto& c = walktest::walkCycle(wf);
    EXPECT_NEAR(c.speed(), c.clipSpeed(), 0.15f * c.clipSpeed());
    if (!wf.project && wf.referenceSpeed > 0) {
      EXPECT_NEAR(c.speed(), wf.referenceSpeed * rep.scale, 0.15f * wf.referenceSpeed * rep.scale);
    }
    EXPECT_GT(c.stepLength(), 0.3f);
    EXPECT_LT(c.stepLength(), 0.9f);
  }
  if (tested < 2) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent";
}

// The closed cycle's foot tracks have no kink anywhere, the loop's wrap included: the planted
// foot's track moves the body, so a kink there is a jump of the actor. Second differences over one
// 1/120 s sample: measured at most 4.4 mm and 0.017 rad on every walk (1.8 mm and 0.006 rad at the
// wrap); the joint-space closure against the next footfall's sample had 92 mm and 0.47 rad at
// 12_03's wrap (its thigh and ankle swap twist there) and 91 mm mid-cycle.
TEST(WalkCycle, FootTracksAreSmoothAcrossTheLoop) {
  int tested = 0;
  for (const auto& wf : kWalks) {
    if (!walktest::walkClip(wf)) continue;
    ++tested;
    SCOPED_TRACE(wf.name);
    const WalkCycle& c = walktest::walkCycle(wf);
    const float dt = 1.0f / 120.0f;
    for (int f = 0; f < 2; ++f)
      for (int k = 0; k < c.sampleCount(); ++k) {
        const float p = static_cast<float>(k) * dt;
        const FootFrame a = c.foot(f, p - dt), b = c.foot(f, p), d = c.foot(f, p + dt);
        ASSERT_LT(glm::length(a.toe - 2.0f * b.toe + d.toe), 0.01f) << "foot " << f << " sample " << k;
        ASSERT_LT(std::fabs(wrapAngle(a.yaw - b.yaw) - wrapAngle(b.yaw - d.yaw)), 0.1f) << "foot " << f << " sample " << k;
      }
  }
  if (tested < 2) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent (only the project's walk was tested)";
}

}  // namespace
}  // namespace gp
