#include "agents/walking/walk_transforms.h"

#include <algorithm>
#include <cmath>

namespace gp {

namespace {
float fin(float v, float def, float lo, float hi) { return std::isfinite(v) ? std::clamp(v, lo, hi) : def; }
}  // namespace

WalkTransforms WalkTransforms::clamped() const {
  WalkTransforms t;
  t.speedModifier = fin(speedModifier, 1.0f, 0.1f, 3.0f);
  t.extentLength = fin(extentLength, 1.0f, 0.2f, 2.0f);
  t.extentHeight = fin(extentHeight, 1.0f, 0.0f, 5.0f);
  t.peak = (std::isfinite(peak) && peak >= 0.0f) ? std::clamp(peak, 0.05f, 0.95f) : -1.0f;
  return t;
}

float shiftPeakFraction(float u, float natural, float wanted) {
  u = std::isfinite(u) ? std::clamp(u, 0.0f, 1.0f) : 0.0f;
  natural = std::isfinite(natural) ? std::clamp(natural, 0.01f, 0.99f) : 0.5f;
  if (!std::isfinite(wanted) || wanted < 0) return u;
  wanted = std::clamp(wanted, 0.01f, 0.99f);
  return u < wanted ? u * natural / wanted : natural + (u - wanted) * (1.0f - natural) / (1.0f - wanted);
}

float extendHeight(float height, float scale) {
  if (!std::isfinite(height) || !std::isfinite(scale)) return 0.0f;
  return std::max(0.0f, height) * std::max(0.0f, scale);
}

}  // namespace gp
