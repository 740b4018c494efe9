// The Kochanek-Bartels path and the step planner's Newton search (thesis 6.2.1, Figure 6.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "agents/walking/step_planner.h"

namespace gp {
namespace {

const std::vector<glm::vec2> kPts = {{0, 0}, {0, 3}, {3, 6}, {6, 6}, {6, 1}};

TEST(WalkSpline, PassesThroughEveryControlPoint) {
  for (float t : {-0.5f, 0.0f, 0.5f}) {
    KochanekBartelsSpline s(kPts, {t, -t, t});
    for (size_t i = 0; i < kPts.size(); ++i) EXPECT_LT(glm::length(s.point(static_cast<float>(i)) - kPts[i]), 1e-5f);
  }
}

TEST(WalkSpline, TensionContinuityBiasShapeTheCurve) {
  // Tension 1 gives zero tangents at the control points; 0 is Catmull-Rom (tangent = half the
  // chord between the neighbours).
  KochanekBartelsSpline cr(kPts), tight(kPts, {1, 0, 0});
  EXPECT_LT(glm::length(tight.derivative(1.0f)), 1e-5f);
  EXPECT_LT(glm::length(cr.derivative(1.0f) - 0.5f * (kPts[2] - kPts[0])), 1e-4f);
  // Bias +1 takes the tangent from the incoming chord only.
  KochanekBartelsSpline b(kPts, {0, 0, 1});
  EXPECT_LT(glm::length(b.derivative(1.001f) - (kPts[1] - kPts[0])), 0.05f);
  // Continuity away from 0 makes the in and out tangents differ (a corner).
  KochanekBartelsSpline c(kPts, {0, -1, 0});
  EXPECT_GT(glm::length(c.derivative(0.9999f) - c.derivative(1.0001f)), 0.5f);
}

TEST(WalkSpline, ArcLengthMatchesAFinePolyline) {
  KochanekBartelsSpline s(kPts);
  double poly = 0;
  glm::vec2 prev = s.point(0);
  for (int i = 1; i <= 40000; ++i) {
    const glm::vec2 p = s.point(4.0f * static_cast<float>(i) / 40000.0f);
    poly += glm::length(p - prev);
    prev = p;
  }
  EXPECT_NEAR(s.arcLength(0, 4), poly, 1e-3 * poly);
  EXPECT_NEAR(s.arcLength(0.3f, 2.7f) + s.arcLength(2.7f, 4.0f) + s.arcLength(0.0f, 0.3f), s.arcLength(0, 4), 1e-3f);
  // The nearest parameter of a point on the curve is its own.
  EXPECT_NEAR(s.nearestParameter(s.point(2.3f)), 2.3f, 1e-3f);
}

TEST(WalkStepPlanner, NextFootfallIsOneStepAwayInAStraightLine) {
  KochanekBartelsSpline s(kPts);
  float t = 0.0f;
  int steps = 0, maxIt = 0;
  bool end = false;
  while (!end && steps < 100) {
    int it = 0;
    const float tn = nextFootfallParameter(s, t, 0.6f, {}, &it, &end);
    if (!end) { EXPECT_NEAR(glm::length(s.point(tn) - s.point(t)), 0.6f, 0.002f) << "at t " << t; }
    EXPECT_GT(tn, t);
    maxIt = std::max(maxIt, it);
    t = tn;
    ++steps;
  }
  EXPECT_TRUE(end);
  EXPECT_EQ(t, s.maxParameter());
  // "Normally only one or two iterations are needed."
  EXPECT_LE(maxIt, 3);
  // About arc length / step length steps.
  EXPECT_NEAR(static_cast<float>(steps), s.arcLength(0, 4) / 0.6f, 2.0f);
}

// Issue 11's slide. Unevenly spaced points make the parameter's speed change a hundredfold between
// segments, and Newton's steps, divided by it, can throw the search far along the curve. (1) A walker
// 180 m from its goal (SteerSuite concentric-circles_500, agent116) walking round a neighbour by a
// point 0.7 m ahead: the short segment to it, its tangent taken from the 180 m chord beside it,
// loops 12 m behind the walker, and the search returned a point 9.4 m back on the loop. (2) Planner
// points 3 cm apart beside a 1 m segment and a 140 m one (hallway-four-way-open): points 4.6 m on,
// and the curve's end 169 m away. The walk warped the body towards those footfalls: metres in a few
// frames. The footfall is one step from C(t), at the first such point along the curve.
TEST(WalkStepPlanner, UnevenlySpacedPointsStillGiveAStepOfOneStepLength) {
  const std::vector<std::vector<glm::vec2>> curves = {
      {{10.33f, -90.93f}, {10.27f, -90.42f}, {9.94f, -89.80f}, {-10.33f, 90.93f}},
      {{49.82f, -1.06f}, {49.36f, -1.28f}, {49.33f, -1.29f}, {48.29f, -1.31f}, {45.58f, -2.34f}, {44.65f, -3.40f},
       {-98.0f, -4.0f}},
      {{-2.97f, -70.74f}, {-2.50f, -70.94f}, {-2.42f, -70.96f}, {-2.40f, -70.62f}, {-4.49f, -61.93f}, {-4.54f, -60.90f},
       {5.0f, 98.0f}}};
  for (size_t k = 0; k < curves.size(); ++k) {
    KochanekBartelsSpline s(curves[k]);
    for (float t0 : {1.0f, 1.5f, 2.0f, 2.7f}) {
      const float t = nextFootfallParameter(s, t0, 0.5f);
      EXPECT_NEAR(glm::length(s.point(t) - s.point(t0)), 0.5f, 0.002f) << "curve " << k << " from t " << t0;
      // The first such point: nothing on the curve before it is a step away.
      float before = 0.0f;
      for (int i = 0; i < 1000; ++i)
        before = std::max(before, glm::length(s.point(t0 + (t - t0) * static_cast<float>(i) / 1000.0f) - s.point(t0)));
      EXPECT_LT(before, 0.5f + 0.002f) << "curve " << k << " from t " << t0;
    }
  }
}

TEST(WalkStepPlanner, FootIsParallelToTheCurveBesideIt) {
  KochanekBartelsSpline s({{0, 0}, {0, 10}});
  const PlannedStep p = planStep(s, 0.0f, 0.5f, 0.1f, 0.0f);  // a left foot, 10 cm left of the line
  EXPECT_NEAR(p.centre.y, 0.5f, 0.002f);
  EXPECT_NEAR(p.foot.p.x, 0.1f, 1e-4f);  // +x is left when facing +z
  EXPECT_NEAR(p.foot.yaw, 0.0f, 1e-4f);
  KochanekBartelsSpline e({{0, 0}, {10, 0}});  // facing +x: left is -z
  const PlannedStep q = planStep(e, 0.0f, 0.5f, 0.1f, 0.0f);
  EXPECT_NEAR(q.foot.p.y, -0.1f, 1e-4f);
  EXPECT_NEAR(q.foot.yaw, 1.5708f, 1e-3f);
}

}  // namespace
}  // namespace gp
