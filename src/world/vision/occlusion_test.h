#pragma once
// The occlusion test of thesis 3.4.4 (Figures 3.2-3.4). It answers "is this target hidden, for a
// long time and over a fair range of head movement, by the occluding objects passed in?", not
// "is it hidden in this instant's image". Only the occluders the caller passes are tested (the
// World passes its list of objects flagged `occluding`, without the target itself).
//
// The test, in the ground plane (x, z), as the thesis gives it:
//  - the region is a rectangle from the eye to the target's centre, as wide as the target
//    (w is half that width), not a triangle with its apex at the eye, so it barely depends on
//    where exactly the eye is;
//  - the height test: an occluder whose top is lower than the target's top cannot hide it;
//  - the min and max signed distances, from the centre line, of the extreme points of the part of
//    the occluder's oriented footprint that lies between the eye and the target;
//  - case (a): both below -w or both above w: rejected; case (b): min < -w and max > w: occluded;
//  - otherwise (cases (c), (d)) the span [min, max] is kept; spans are merged when they overlap
//    (newMin < oldMax AND newMax > oldMin; the printed OR is a slip), and the target is occluded
//    when a merged span covers the region's width (min < -w and max > w).
#include <span>
#include <string>
#include <vector>

#include "world/vision/oriented_box.h"

namespace gp::vision {

// The object being tested.
struct OcclusionTarget {
  glm::vec3 position{0.0f};  // m, centre of the target's bottom (the point it stands on)
  float halfWidth = 0.25f;   // w, m: half the target's width across the line of sight; > 0
  float height = 1.0f;       // m, from its bottom to its top; >= 0
};

// The target for an oriented box seen from `eye`: w is the half extent of the box's footprint
// across the horizontal line of sight to its centre, height its top minus its bottom.
OcclusionTarget occlusionTargetFromBox(const OrientedBox& box, glm::vec3 eye);

enum class OcclusionReason {
  Visible,        // no occluder, alone or with others, covers the region
  FullyOccluded,  // case (b): one occluder spans the whole region
  SpansCover,     // partial spans of several occluders merged into one that covers the region
  TargetAtEye,    // the target's centre is (horizontally) at the eye: nothing can be between
};
const char* toString(OcclusionReason r);  // "visible", "fully_occluded", "spans_cover", "target_at_eye"

// A partial occlusion span: signed distances from the centre line (m; positive on the side of
// +x when looking along +z), and the occluders (indices into the caller's list) that make it up.
struct OcclusionSpan {
  float min = 0.0f, max = 0.0f;
  std::vector<int> occluders;
};

struct OcclusionResult {
  bool occluded = false;
  OcclusionReason reason = OcclusionReason::Visible;
  int occluder = -1;                 // FullyOccluded: index of the occluder in the caller's list
  OcclusionSpan cover;               // SpansCover: the merged span that covers the region
  std::vector<OcclusionSpan> spans;  // the merged partial spans when the test ended
  float halfWidth = 0.0f;            // w used, m
  float length = 0.0f;               // length of the region (horizontal eye-to-target distance), m
};

// The test. Throws gp::Error if any input is NaN or infinite, if w <= 0 or height < 0, or if an
// occluder is not a valid box (see validate()). Stops at the first occluder of case (b) or the
// first covering merged span; the rest are not examined (the thesis iterates the same way).
OcclusionResult testOcclusion(glm::vec3 eye, const OcclusionTarget& target, std::span<const OrientedBox> occluders);

// A one-line explanation ("fully occluded by wall", "occluded by spans of wall, hedge covering
// [-0.61, 0.70] m", "visible"). `names[i]` names occluder i; indices are used if names is short.
std::string describe(const OcclusionResult& r, std::span<const std::string> names = {});

}  // namespace gp::vision
