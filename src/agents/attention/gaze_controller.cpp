#include "agents/attention/gaze_controller.h"

#include <algorithm>
#include <cmath>

namespace gp {

namespace {
// Moves (y, p) towards (ty, tp) by at most `step` degrees along the straight line between them.
// Returns true when it arrived.
bool approach(double& y, double& p, double ty, double tp, double step) {
  const double dy = ty - y, dp = tp - p;
  const double d = std::hypot(dy, dp);
  if (d <= step || d < 1e-9) {
    y = ty;
    p = tp;
    return true;
  }
  y += dy * step / d;
  p += dp * step / d;
  return false;
}
double approach1(double v, double t, double step) {
  if (std::abs(t - v) <= step) return t;
  return v + (t > v ? step : -step);
}
}  // namespace

bool GazeController::withinEyes(double yaw, double pitch, const GazeLimits& l) const {
  return std::abs(yaw - s_.headYaw) <= l.headThresholdYaw + 1e-9 && std::abs(pitch - s_.headPitch) <= l.headThresholdPitch + 1e-9;
}

void GazeController::update(double yaw, double pitch, const GazeLimits& l, double dt, double speedOverride) {
  const double ty = std::clamp(yaw, -kMaxHeadYaw, kMaxHeadYaw);
  const double tp = std::clamp(pitch, -kMaxHeadPitch, kMaxHeadPitch);
  const double speed = speedOverride > 0 ? speedOverride : l.headSpeed;
  if (!l.keepHeadStill) {
    const bool nearCentre = std::abs(ty) <= l.headThresholdYaw && std::abs(tp) <= l.headThresholdPitch;
    double gy = ty, gp = tp;
    if (nearCentre) {
      // Within reach of the eyes from straight ahead: the head returns to the centre.
      gy = 0;
      gp = 0;
      s_.headMoving = (s_.headYaw != 0 || s_.headPitch != 0) ? 1 : 0;
    } else if (!withinEyes(ty, tp, l)) {
      s_.headMoving = 1;
    }
    if (s_.headMoving) {
      if (approach(s_.headYaw, s_.headPitch, gy, gp, speed * dt)) s_.headMoving = 0;
    }
  }
  if (!l.keepShouldersStill) {
    const double goal = std::abs(s_.headYaw) > l.shoulderThresholdYaw ? 0.5 * s_.headYaw : 0.0;
    s_.shoulderYaw = std::clamp(approach1(s_.shoulderYaw, goal, 0.5 * speed * dt), -kMaxShoulderYaw, kMaxShoulderYaw);
  }
}

}  // namespace gp
