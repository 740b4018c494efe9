#include "agents/walking/ground.h"

#include <cmath>

namespace gp {

void Ground::reset(int foot) {
  planted_ = foot == 1 ? 1 : 0;
  sinceSwitch_ = 1e9f;
}

int Ground::choose(const GroundFoot& l, const GroundFoot& r) const {
  const float leg = params_.legLength > 0 ? params_.legLength : 0.86f;
  const float dh = l.height - r.height;
  if (dh < -params_.clearlyLower * leg) return 0;  // left clearly lower
  if (dh > params_.clearlyLower * leg) return 1;
  const float still = params_.stillSpeed * leg;
  if (std::fabs(l.forwardVelocity) < still && std::fabs(r.forwardVelocity) < still) return planted_;
  // Both moving alike (double support: both feet still in the world move back together): keep the
  // last planted foot, so noise cannot swap it.
  if (std::fabs(l.forwardVelocity - r.forwardVelocity) < still) return planted_;
  // Backwards fastest (most negative forward velocity) is planted.
  return l.forwardVelocity < r.forwardVelocity ? 0 : 1;
}

int Ground::update(const GroundFoot& l, const GroundFoot& r, float dt) {
  if (std::isfinite(dt) && dt > 0) sinceSwitch_ += dt;
  const int c = choose(l, r);
  if (c != planted_ && sinceSwitch_ >= params_.minStance) {
    planted_ = c;
    sinceSwitch_ = 0.0f;
  }
  return planted_;
}

void Ground::save(StateWriter& w) const {
  w.pod(planted_);
  w.pod(sinceSwitch_);
}

void Ground::load(StateReader& r) {
  const auto p = r.pod<int32_t>();
  const auto s = r.pod<float>();
  planted_ = p == 1 ? 1 : 0;
  sinceSwitch_ = std::isfinite(s) ? s : 1e9f;
}

}  // namespace gp
