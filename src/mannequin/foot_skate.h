#pragma once
// The foot-skate metric: how far a planted foot slides during each stance phase. A foot is planted
// in a frame when its toe joint (ball of the foot) is within 3 % of the leg length of that foot's
// lowest height in the clip and moves horizontally slower than 25 % of a leg length per second;
// runs of planted frames at least 0.1 s long are stance phases. A stance's drift is the largest
// horizontal distance of the toe joint from where it was at the stance's first frame.
#include <vector>

#include "mannequin/motion_clip.h"

namespace gp {

struct StancePhase {
  int foot = 0;           // 0 left, 1 right
  int firstFrame = 0;     // frames at `fps` from the clip's start
  int lastFrame = 0;
  float drift = 0.0f;     // metres
};

struct FootSkateReport {
  std::vector<StancePhase> stances;
  float maxDrift = 0.0f;  // metres, over all stances (0 without stances)
};

// `clip` must have the left/right foot and toe roles and the thigh/shin roles (for the leg length).
FootSkateReport measureFootSkate(const MotionClip& clip, double fps);

}  // namespace gp
