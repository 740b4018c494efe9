#include "agents/walking/step_planner.h"

#include <algorithm>
#include <cmath>

namespace gp {

float curveYaw(const KochanekBartelsSpline& s, float t) {
  glm::vec2 d = s.derivative(t);
  if (glm::length(d) < 1e-6f) d = s.point(std::min(s.maxParameter(), t + 0.01f)) - s.point(std::max(0.0f, t - 0.01f));
  return glm::length(d) > 1e-9f ? yawOf(d) : 0.0f;
}

float nextFootfallParameter(const KochanekBartelsSpline& s, float t, float sl, const StepPlannerParams& p, int* iterations,
                            bool* atEnd) {
  if (iterations) *iterations = 0;
  if (atEnd) *atEnd = false;
  const float m = s.maxParameter();
  t = std::isfinite(t) ? std::clamp(t, 0.0f, m) : 0.0f;
  if (!(sl > 0) || !std::isfinite(sl) || m <= 0) return t;
  const glm::vec2 c = s.point(t);
  if (glm::length(s.point(m) - c) <= sl) {
    if (atEnd) *atEnd = true;
    return m;
  }
  // First approximation from the next control point that is at least sl away.
  float ti = std::floor(t) + 1.0f;
  while (ti < m && glm::length(s.point(ti) - c) < sl) ti += 1.0f;
  ti = std::min(ti, m);
  const float d = glm::length(s.point(ti) - c);
  float tp = d > 1e-6f ? t + (sl / d) * (ti - t) : ti;
  const float tol = std::clamp(std::isfinite(p.tolerance) ? p.tolerance : 0.002f, 1e-5f, 0.05f);
  const int maxIt = std::clamp(p.maxIterations, 1, 50);
  int it = 0;
  for (; it < maxIt; ++it) {
    const float dp = glm::length(s.point(tp) - c);
    if (std::fabs(dp - sl) <= tol) break;
    const float sp = std::max(s.speed(tp), 1e-4f);
    tp = std::clamp(tp - (dp - sl) / sp, t, m);
  }
  if (iterations) *iterations = it;
  // Newton's answer is kept when it converged. It can fail where the points are unevenly spaced (each segment is one unit of parameter): the
  // parameter's speed changes a hundredfold between a 3 cm segment (two planner points) and the
  // 1 m one beside it, and a step divided by the small speed threw it to a point metres on, or to
  // the curve's end 170 m away (SteerSuite hallway-four-way-open); a 0.7 m segment to a detour
  // point before a goal 180 m on loops 12 m back, and it returned a point 9.4 m back on the loop
  // (concentric-circles_500). The walk warps the body towards the planned foot, so the body slid
  // metres in a few frames. Then the first parameter after t at sl from C(t) is found by marching
  // along the curve (a fifth of a step at a time) and bisecting.
  const float dp = glm::length(s.point(tp) - c);
  if (std::fabs(dp - sl) <= tol) return tp;
  float lo = t, hi = m;
  for (float u = t; u < m;) {
    const float h = std::clamp(0.2f * sl / std::max(s.speed(u), 1e-4f), 1e-4f, 0.25f);
    const float v = std::min(m, u + h);
    if (glm::length(s.point(v) - c) >= sl) {
      lo = u;
      hi = v;
      break;
    }
    u = v;
  }
  for (int k = 0; k < 40; ++k) {
    const float mid = 0.5f * (lo + hi);
    const float dm = glm::length(s.point(mid) - c);
    if (std::fabs(dm - sl) <= tol) return mid;
    (dm < sl ? lo : hi) = mid;
  }
  return hi;
}

PlannedStep planStep(const KochanekBartelsSpline& s, float t, float sl, float side, float toeOut,
                     const StepPlannerParams& p) {
  PlannedStep r;
  r.t = nextFootfallParameter(s, t, sl, p, &r.iterations, &r.atEnd);
  r.centre = s.point(r.t);
  const float yaw = curveYaw(s, r.t);
  r.foot.p = r.centre + rotateYaw({side, 0.0f}, yaw);
  r.foot.yaw = wrapAngle(yaw + toeOut);
  return r;
}

}  // namespace gp
