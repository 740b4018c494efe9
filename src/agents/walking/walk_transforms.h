#pragma once
// The walk transforms (thesis 6.2.1, Figure 6.6), motion warps on the straightened walk:
//  * speed modifier: the cycle plays faster or slower (time scale), so steps take less or more time;
//  * transform extent: the motion covers more or less space - steps longer/shorter (the planned
//    step length scales) and higher/lower (the swing foot's height above the floor scales);
//  * shift peak: the swing foot's highest point moves to another moment of the step.
namespace gp {

struct WalkTransforms {
  float speedModifier = 1.0f;  // time scale of the cycle, 0.1..3, default 1 (1.5 = 1.5 x as fast)
  float extentLength = 1.0f;   // step length scale, 0.2..2, default 1 (taken at each step's start)
  float extentHeight = 1.0f;   // swing height scale, 0..5, default 1
  float peak = -1.0f;          // fraction of the swing at which the foot is highest, 0.05..0.95;
                               // -1 (default) keeps the clip's own timing
  WalkTransforms clamped() const;  // ranges applied; non-finite values become the defaults
};

// Shift peak as a time warp of the swing: the fraction u (0..1) of the swing at which to read the
// natural motion so that its peak (at `natural`) appears at `wanted`. Piecewise linear, monotone,
// 0 -> 0 and 1 -> 1.
float shiftPeakFraction(float u, float natural, float wanted);

// Transform extent on a height above the floor (metres): scaled by `scale`, never below the floor.
float extendHeight(float height, float scale);

}  // namespace gp
