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
  return tp;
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
