#pragma once
// The footfall detector (thesis 6.2.1: "the agent automatically works out where ... footfalls are
// within the motion ... without the need for any preprocessing or annotating"). It runs Ground
// (Figure 6.1) over a straightened walk: a footfall is a frame where the planted foot changes to
// the other foot. Heights and speeds are in the body frame, so a capture's floor height, slope,
// travel and foot skating do not matter; thresholds scale with leg length and durations are in
// seconds, so units and frame rates do not either.
#include <vector>

#include "agents/walking/ground.h"
#include "agents/walking/straightened_walk.h"

namespace gp {

struct Footfall {
  int foot = 0;       // 0 left, 1 right: the foot that lands (becomes planted)
  int frame = 0;      // frame of the straightened walk
  float time = 0.0f;  // seconds from the straightened walk's first frame
};

struct FootfallResult {
  std::vector<int> planted;          // per frame: 0 left, 1 right
  std::vector<Footfall> footfalls;   // in time order; feet alternate by construction
};

// `params.legLength` <= 0 takes the walk's leg length.
FootfallResult detectFootfalls(const StraightenedWalk& walk, GroundParams params = {});
// The same over raw per-frame foot tracks (body frame), `dt` seconds apart.
FootfallResult detectFootfalls(const std::vector<FootFrame>& left, const std::vector<FootFrame>& right, float dt,
                               const GroundParams& params);

}  // namespace gp
