// The walk generator (thesis 6.2.1): Ground in the world, curve following, the transforms, edits
// while walking and the saved state. Runs on the project's walk and, when present, the captures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "agents/walking/walk_generator.h"
#include "comms/error.h"
#include "walk_test_util.h"

namespace gp {
namespace {
using walktest::kWalks;

struct WalkRun {
  std::vector<WalkFrame> frames;
  std::vector<glm::vec3> toe[2];  // world toe positions per frame
  std::vector<glm::vec2> planned; // per landing, where it was planned
  std::vector<glm::vec3> landedAt;
  std::vector<int> landedFoot;
  std::vector<float> landTime;
};

WalkRun walk(WalkGenerator& g, float seconds, float fps = 60.0f) {
  WalkRun r;
  const Skeleton& s = g.cycle().skeleton();
  const int toe[2] = {s.joint(Role::LeftToe), s.joint(Role::RightToe)};
  const int n = static_cast<int>(seconds * fps);
  PlanarFrame planned = g.plannedFootfall();
  for (int i = 0; i < n; ++i) {
    WalkFrame f;
    g.advance(1.0f / fps, f);
    const auto jp = jointPositions(s, f.pose, f.root);
    for (int k = 0; k < 2; ++k) r.toe[k].push_back(jp[static_cast<size_t>(toe[k])]);
    if (f.landed >= 0) {
      r.planned.push_back(planned.p);
      r.landedAt.push_back(jp[static_cast<size_t>(toe[f.landed])]);
      r.landedFoot.push_back(f.landed);
      r.landTime.push_back(static_cast<float>(i + 1) / fps);
    }
    planned = g.plannedFootfall();
    r.frames.push_back(std::move(f));
  }
  return r;
}

// Largest horizontal drift of the planted foot's toe within any stance.
float maxStanceDrift(const WalkRun& r) {
  float worst = 0.0f;
  size_t s = 0;
  for (size_t i = 1; i <= r.frames.size(); ++i) {
    if (i == r.frames.size() || r.frames[i].planted != r.frames[s].planted) {
      const int f = r.frames[s].planted;
      for (size_t k = s; k < i; ++k) {
        const glm::vec3 d = r.toe[f][k] - r.toe[f][s];
        worst = std::max(worst, std::hypot(d.x, d.z));
      }
      s = i;
    }
  }
  return worst;
}

float maxRootJumpAtSwitch(const WalkRun& r) {
  float jump = 0.0f;
  for (size_t i = 2; i < r.frames.size(); ++i)
    if (r.frames[i].planted != r.frames[i - 1].planted) {
      // The change of the frame-to-frame step: a jump shows as a step unlike its neighbour.
      const glm::vec3 d1 = r.frames[i].root.translation - r.frames[i - 1].root.translation;
      const glm::vec3 d0 = r.frames[i - 1].root.translation - r.frames[i - 2].root.translation;
      jump = std::max(jump, glm::length(d1 - d0));
    }
  return jump;
}

std::shared_ptr<const WalkCycle> cycleOf(const walktest::WalkFile& wf) {
  return std::make_shared<WalkCycle>(walktest::walkCycle(wf));
}

// Along a straight line: steps alternate, the planted foot stays put, the speed is the clip's own,
// the footfalls land where planned and the root never jumps more than 1 cm between frames when the
// planted foot changes (issue 6), on every walk. Before the cycle was closed against its own
// continuation in foot space, its foot tracks smoothed and the velocity change at a footfall eased
// out, 12_03 jumped 103 mm (its retargeted thigh and ankle swap twist in one sample at a footfall,
// which the joint-space closure carried into the feet) and 02_02 13 mm (jittery toes).
TEST(WalkGenerator, StraightLineOnEveryWalk) {
  int tested = 0;
  for (const auto& wf : kWalks) {
    if (!walktest::walkClip(wf)) continue;
    ++tested;
    SCOPED_TRACE(wf.name);
    auto cyc = cycleOf(wf);
    WalkGenerator g(cyc);
    g.start({});
    g.addDestination({0.0f, 40.0f});
    const WalkRun r = walk(g, 5.0f);
    ASSERT_GE(r.landedFoot.size(), 6u);
    for (size_t k = 1; k < r.landedFoot.size(); ++k) EXPECT_NE(r.landedFoot[k], r.landedFoot[k - 1]);
    EXPECT_LT(maxStanceDrift(r), 0.02f);
    EXPECT_LT(maxRootJumpAtSwitch(r), 0.01f);
    for (size_t k = 0; k < r.planned.size(); ++k)
      EXPECT_LT(glm::length(r.planned[k] - glm::vec2(r.landedAt[k].x, r.landedAt[k].z)), 0.03f) << "footfall " << k;
    const size_t i0 = 60;  // after the first second
    const float speed = (r.frames.back().root.translation.z - r.frames[i0].root.translation.z) /
                        (static_cast<float>(r.frames.size() - 1 - i0) / 60.0f);
    EXPECT_NEAR(speed, cyc->clipSpeed(), 0.15f * cyc->clipSpeed());
    // It stays on the line.
    for (const auto& f : r.frames) ASSERT_LT(std::fabs(f.root.translation.x), 0.1f);
    for (const auto& f : r.frames) ASSERT_TRUE(f.pose.finite());
  }
  if (tested < 2) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent (only the project's walk was tested)";
}

float distanceToCurve(const KochanekBartelsSpline& s, glm::vec2 p) {
  return glm::length(s.point(s.nearestParameter(p)) - p);
}

// Curve following: through three destinations with 90-degree bends; the pelvis stays within 10 cm
// of the spline and every footfall is within 3 cm of its planned position; it stops at the end.
TEST(WalkGenerator, FollowsTheCurveThroughItsDestinations) {
  for (int w : {0, 1}) {
    if (!walktest::walkClip(kWalks[w])) continue;
    SCOPED_TRACE(kWalks[w].name);
    WalkGenerator g(cycleOf(kWalks[w]));
    g.start({});
    g.addDestination({0.0f, 3.0f});
    g.addDestination({3.0f, 6.0f});
    g.addDestination({6.0f, 6.0f});
    const KochanekBartelsSpline path = g.path();
    const WalkRun r = walk(g, 14.0f);
    const int pelvis = g.cycle().skeleton().joint(Role::Pelvis);
    float worst = 0.0f;
    for (const auto& f : r.frames) {
      const glm::vec3 p = f.root.apply(f.pose.translation[static_cast<size_t>(pelvis)]);
      worst = std::max(worst, distanceToCurve(path, {p.x, p.z}));
    }
    EXPECT_LT(worst, 0.10f);
    ASSERT_GE(r.planned.size(), 10u);
    for (size_t k = 0; k < r.planned.size(); ++k)
      EXPECT_LT(glm::length(r.planned[k] - glm::vec2(r.landedAt[k].x, r.landedAt[k].z)), 0.03f) << "footfall " << k;
    EXPECT_LT(maxStanceDrift(r), 0.02f);
    EXPECT_FALSE(r.frames.back().walking);
    const glm::vec3 end = r.frames.back().root.translation;
    // It stops with its last foot at the end, so the body is within a step of it.
    EXPECT_LT(glm::length(glm::vec2(end.x, end.z) - glm::vec2(6.0f, 6.0f)), 0.75f * g.cycle().stepLength());
    // It faces along the last leg (+x) at the end.
    const glm::vec3 fwd = r.frames.back().root.rotation * glm::vec3(0, 0, 1);
    EXPECT_GT(fwd.x, 0.9f);
    EXPECT_TRUE(g.destinations().empty());
  }
}

float straightSpeed(WalkTransforms t, float* stepLen = nullptr, float* maxToe = nullptr, float* peakAt = nullptr) {
  WalkGenerator g(cycleOf(kWalks[0]));
  g.setTransforms(t);
  g.start({});
  g.addDestination({0.0f, 60.0f});
  const WalkRun r = walk(g, 4.0f);
  const size_t i0 = 60;
  if (stepLen) {
    float sum = 0;
    int n = 0;
    for (size_t k = 2; k < r.landedAt.size(); ++k, ++n) sum += r.landedAt[k].z - r.landedAt[k - 1].z;
    *stepLen = n ? sum / static_cast<float>(n) : 0.0f;
  }
  if (maxToe || peakAt) {
    // The left toe during one swing: between the 3rd and 4th landing of the left foot... any swing
    // of the left foot after the first second.
    float best = -1e9f, at = 0;
    std::vector<float> lt;
    for (size_t k = 0; k < r.landTime.size(); ++k)
      if (r.landedFoot[k] == 0 && r.landTime[k] > 1.5f) lt.push_back(r.landTime[k]);
    const float t1 = lt.at(0), t0 = t1 - g.cycle().swingDuration(0) / t.speedModifier;
    for (size_t i = 0; i < r.frames.size(); ++i) {
      const float ti = static_cast<float>(i + 1) / 60.0f;
      if (ti < t0 || ti > t1) continue;
      if (r.toe[0][i].y > best) best = r.toe[0][i].y, at = (ti - t0) / (t1 - t0);
    }
    if (maxToe) *maxToe = best;
    if (peakAt) *peakAt = at;
  }
  return (r.frames.back().root.translation.z - r.frames[i0].root.translation.z) /
         (static_cast<float>(r.frames.size() - 1 - i0) / 60.0f);
}

TEST(WalkTransforms, SpeedModifierScalesTheSpeed) {
  const float v1 = straightSpeed({});
  WalkTransforms t;
  t.speedModifier = 1.5f;
  EXPECT_NEAR(straightSpeed(t) / v1, 1.5f, 0.05f);
  t.speedModifier = 0.7f;
  EXPECT_NEAR(straightSpeed(t) / v1, 0.7f, 0.05f);
}

TEST(WalkTransforms, ExtentLengthensTheSteps) {
  float s1 = 0, s2 = 0;
  straightSpeed({}, &s1);
  WalkTransforms t;
  t.extentLength = 1.2f;
  straightSpeed(t, &s2);
  EXPECT_NEAR(s1, 0.5f, 0.02f);
  EXPECT_NEAR(s2 / s1, 1.2f, 0.03f);
}

TEST(WalkTransforms, ExtentHeightRaisesTheSwingAndShiftPeakMovesItsTop) {
  float h1 = 0, h2 = 0, p1 = 0, pEarly = 0, pLate = 0;
  straightSpeed({}, nullptr, &h1, &p1);
  WalkTransforms t;
  t.extentHeight = 2.0f;
  straightSpeed(t, nullptr, &h2);
  EXPECT_GT(h2 - h1, 0.02f);  // the toe's top of swing is higher
  t = {};
  t.peak = 0.25f;
  straightSpeed(t, nullptr, nullptr, &pEarly);
  t.peak = 0.75f;
  straightSpeed(t, nullptr, nullptr, &pLate);
  EXPECT_NEAR(pEarly, 0.25f, 0.1f);
  EXPECT_NEAR(pLate, 0.75f, 0.1f);
  EXPECT_NEAR(shiftPeakFraction(0.25f, 0.6f, 0.25f), 0.6f, 1e-6f);
  EXPECT_NEAR(shiftPeakFraction(1.0f, 0.6f, 0.25f), 1.0f, 1e-6f);
}

// Destinations added, moved and removed while walking.
TEST(WalkGenerator, DestinationsCanChangeWhileWalking) {
  WalkGenerator g(cycleOf(kWalks[0]));
  g.start({});
  g.addDestination({0.0f, 10.0f});
  WalkRun a = walk(g, 2.0f);
  g.moveDestination(0, {4.0f, 6.0f});
  g.addDestination({4.0f, 9.0f});
  g.addDestination({-20.0f, 9.0f});
  g.removeDestination(2);
  EXPECT_THROW(g.removeDestination(5), Error);
  EXPECT_THROW(g.addDestination({NAN, 0.0f}), Error);
  EXPECT_EQ(g.destinations().size(), 2u);
  const WalkRun b = walk(g, 14.0f);
  EXPECT_FALSE(b.frames.back().walking);
  const glm::vec3 end = b.frames.back().root.translation;
  EXPECT_LT(glm::length(glm::vec2(end.x, end.z) - glm::vec2(4.0f, 9.0f)), 0.75f * g.cycle().stepLength());
  EXPECT_LT(maxStanceDrift(b), 0.02f);
  EXPECT_LT(maxRootJumpAtSwitch(b), 0.01f);
  for (size_t k = 0; k < b.planned.size(); ++k)
    EXPECT_LT(glm::length(b.planned[k] - glm::vec2(b.landedAt[k].x, b.landedAt[k].z)), 0.03f);
  // Walking again after arriving.
  g.addDestination({4.0f, 12.0f});
  const WalkRun c = walk(g, 6.0f);
  EXPECT_LT(glm::length(glm::vec2(c.frames.back().root.translation.x, c.frames.back().root.translation.z) -
                        glm::vec2(4.0f, 12.0f)), 0.75f * g.cycle().stepLength());
}

// Arrival ends with a closing step: the trailing foot is brought up and the body stops on the
// curve's end (the arriving step alone left it between the feet, 22-36 cm short in these three
// walks), the planted foot still, the closing footfall where it was planned.
// Straight on, after a gentle bend and after a sharp one.
TEST(WalkGenerator, StopsWithTheBodyOnTheCurvesEnd) {
  for (const glm::vec2 end : {glm::vec2(0.0f, 3.0f), glm::vec2(1.5f, 3.2f), glm::vec2(-2.0f, 1.0f)}) {
    SCOPED_TRACE(std::to_string(end.x) + ", " + std::to_string(end.y));
    WalkGenerator g(cycleOf(kWalks[0]));
    g.start({});
    g.addDestination(end);
    const WalkRun r = walk(g, 8.0f);
    ASSERT_FALSE(r.frames.back().walking);
    EXPECT_LT(glm::length(g.body().p - end), 0.01f) << "body at (" << g.body().p.x << ", " << g.body().p.y << ")";
    EXPECT_LT(maxStanceDrift(r), 0.02f);
    ASSERT_FALSE(r.planned.empty());
    EXPECT_LT(glm::length(r.planned.back() - glm::vec2(r.landedAt.back().x, r.landedAt.back().z)), 0.03f) << "the closing footfall";
  }
}

// Issue 11's slide (SteerSuite concentric-circles_500, agent116 at frame 8, moved to the origin):
// the walk sets off with a detour point 0.7 m ahead and its goal 182 m on. The spline's segment to
// the detour point loops 12 m back (its end tangent comes from the 182 m chord), the step planner's
// Newton search failed on it and returned a footfall 9.4 m back, and the walk warped the body
// towards it: 2 m in one 0.05 s frame, the planted foot dragged off the floor. Now every footfall
// is one step from the last and the body moves at walking speed.
TEST(WalkGenerator, ADetourPointCloseAheadOfAFarGoalIsWalkedWithoutASlide) {
  WalkGenerator g(cycleOf(kWalks[0]));
  g.start({{0.0f, 0.0f}, glm::radians(-6.7f)});
  g.addDestination({-0.33f, 0.62f});
  g.addDestination({-20.6f, 181.35f});
  const WalkRun r = walk(g, 3.0f, 20.0f);
  float step = 0.0f;
  for (size_t i = 1; i < r.frames.size(); ++i) {
    const glm::vec3 d = r.frames[i].root.translation - r.frames[i - 1].root.translation;
    step = std::max(step, std::hypot(d.x, d.z));
  }
  std::printf("largest step %.3f m per frame\n", step);
  EXPECT_LT(step, 0.2f);  // 1 m/s is 0.05 m per frame
  EXPECT_LT(maxStanceDrift(r), 0.02f);
  ASSERT_GE(r.planned.size(), 3u);
  for (size_t k = 1; k < r.planned.size(); ++k)
    EXPECT_LT(glm::length(r.planned[k] - r.planned[k - 1]), 2.0f * g.cycle().stepLength()) << "footfall " << k;
}

// The state round-trips: a generator loaded from a snapshot continues exactly as the original.
TEST(WalkGenerator, SavedStateContinuesIdentically) {
  auto cyc = cycleOf(kWalks[0]);
  WalkGenerator g(cyc);
  g.start({{1.0f, 2.0f}, 0.5f});
  g.addDestination({3.0f, 5.0f});
  g.addDestination({0.0f, 8.0f});
  walk(g, 2.3f);
  std::vector<uint8_t> blob;
  StateWriter w(blob);
  g.save(w);
  w.finish();
  WalkGenerator h(cyc);
  StateReader rd(blob.data(), blob.size());
  h.load(rd);
  EXPECT_TRUE(rd.atEnd());
  const WalkRun a = walk(g, 3.0f), b = walk(h, 3.0f);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    ASSERT_EQ(a.frames[i].root.translation, b.frames[i].root.translation);
    ASSERT_EQ(a.frames[i].pose.rotation, b.frames[i].pose.rotation);
  }
  // A truncated blob is refused and changes nothing.
  WalkGenerator k(cyc);
  StateReader bad(blob.data(), blob.size() / 2);
  EXPECT_ANY_THROW(k.load(bad));
  EXPECT_FALSE(k.walking());
}

TEST(WalkGenerator, BadTimeStepsNeverMakeNaN) {
  WalkGenerator g(cycleOf(kWalks[0]));
  g.start({});
  g.addDestination({0.0f, 0.001f});  // a destination under the feet
  WalkFrame f;
  for (float dt : {NAN, -1.0f, 0.0f, 1e9f, 1.0f / 60.0f}) {
    g.advance(dt, f);
    ASSERT_TRUE(f.pose.finite());
    ASSERT_TRUE(std::isfinite(f.root.translation.x) && std::isfinite(f.root.translation.z));
  }
}

}  // namespace
}  // namespace gp
