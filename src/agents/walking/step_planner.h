#pragma once
// The step planner (thesis 6.2.1, Curve following, Figure 6.3): at the start of each step the next
// footfall is placed on the curve one normal step length away, as a straight line, from the
// current position. First approximation from the distance d to the next control point at
// parameter t_i:  t' = t + (sl / d)(t_i - t)  (the control point after it when that one is closer
// than sl); then Newton steps on the parameter t'' = t' - (d' - sl) / speed(t') (the printed
// equation multiplies by the speed; dividing converts a length error into a parameter change -
// see the thesis README) until |d' - sl| is within the tolerance. The foot is set parallel to the
// curve, beside it by its normal distance from the body's centre line.
#include "agents/walking/kochanek_bartels.h"
#include "agents/walking/planar_frame.h"

namespace gp {

struct StepPlannerParams {
  float tolerance = 0.002f;  // metres, |d' - sl| accepted; 1e-5..0.05, default 0.002
  int maxIterations = 8;     // Newton steps; 1..50, default 8
};

struct PlannedStep {
  float t = 0.0f;          // the curve parameter of the footfall's centre point
  glm::vec2 centre{0.0f};  // the curve point (metres)
  PlanarFrame foot;        // the footfall: beside the centre, yaw along the curve (+ toe-out)
  int iterations = 0;      // Newton steps taken
  bool atEnd = false;      // the curve's end was nearer than sl: the step stops there
};

// The parameter one straight-line step length `sl` (metres, > 0) from the curve at `t`.
// Returns the curve's end when it is nearer than sl (and sets atEnd).
float nextFootfallParameter(const KochanekBartelsSpline& s, float t, float sl, const StepPlannerParams& p = {},
                            int* iterations = nullptr, bool* atEnd = nullptr);

// The footfall for a foot `side` metres to the left (+) or right (-) of the curve, turned `toeOut`
// radians from the curve's direction (+left).
PlannedStep planStep(const KochanekBartelsSpline& s, float t, float sl, float side, float toeOut,
                     const StepPlannerParams& p = {});

// The curve's direction (yaw) at t.
float curveYaw(const KochanekBartelsSpline& s, float t);

}  // namespace gp
