#pragma once
// Ground (thesis 6.2.1, Figure 6.1): which foot is planted on the floor in a locally defined walk.
//  (a) a foot clearly lower than the other is planted;
//  (b) otherwise the foot moving backwards fastest (forwards slowest) relative to the body is;
//  (c) with neither foot moving, the last planted foot stays planted; likewise when both move at
//      speeds closer than the still speed (double support), so noise cannot swap the feet.
// A minimum stance time (seconds, so the same at any frame rate) stops the choice chattering
// during double support. Thresholds scale with leg length so they hold in any capture's units.
#include <cstdint>

#include "comms/state_io.h"

namespace gp {

struct GroundParams {
  float legLength = 0.86f;        // metres (thigh + shin), range 0.3..1.5, default 0.86
  float clearlyLower = 0.04f;     // a foot lower by this many leg lengths is planted (a); 0.005..0.2, default 0.04
  float stillSpeed = 0.05f;       // feet slower than this (leg lengths/s) are "not moving" (c); 0..1, default 0.05
  float minStance = 0.12f;        // seconds a newly planted foot stays planted; 0..0.5, default 0.12
};

// One foot as Ground sees it: height (metres, any common datum, e.g. the sole's lowest point in the
// body frame) and forward velocity relative to the body (m/s, +z forward).
struct GroundFoot {
  float height = 0.0f;
  float forwardVelocity = 0.0f;
};

class Ground {
 public:
  explicit Ground(GroundParams p = {}) : params_(p) {}
  const GroundParams& params() const { return params_; }
  void setParams(const GroundParams& p) { params_ = p; }
  // Starts with `foot` (0 left, 1 right) planted.
  void reset(int foot);
  // Decides the planted foot for a frame `dt` seconds after the previous one. Returns 0 or 1.
  int update(const GroundFoot& left, const GroundFoot& right, float dt);
  int planted() const { return planted_; }
  // The heuristic alone, without the stance-time filter: what Figure 6.1 would choose.
  int choose(const GroundFoot& left, const GroundFoot& right) const;

  void save(StateWriter& w) const;
  void load(StateReader& r);

 private:
  GroundParams params_;
  int32_t planted_ = 0;
  float sinceSwitch_ = 1e9f;  // seconds since the planted foot last changed
};

}  // namespace gp
