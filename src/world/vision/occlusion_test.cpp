#include "world/vision/occlusion_test.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "comms/error.h"

namespace gp::vision {

namespace {

// Below this horizontal eye-to-target distance (m) the line of sight has no direction.
constexpr float kAtEye = 1e-5f;

// Line-of-sight frame in the ground plane: s along the line from the eye, d across it.
struct SightFrame {
  glm::vec2 origin, along, across;
  glm::vec2 toLocal(glm::vec2 p) const {
    const glm::vec2 r = p - origin;
    return {glm::dot(r, along), glm::dot(r, across)};
  }
};

// Keeps the part of a convex polygon (in (s, d)) with lo <= s <= hi (Sutherland-Hodgman, two planes).
Polygon2 clipToSlab(const Polygon2& in, float lo, float hi) {
  auto clip = [](const Polygon2& poly, float bound, float sign) {
    Polygon2 out;
    for (int i = 0; i < poly.n; ++i) {
      const glm::vec2 a = poly.p[i], b = poly.p[(i + 1) % poly.n];
      const float fa = sign * (a.x - bound), fb = sign * (b.x - bound);  // >= 0 inside
      if (fa >= 0.0f && out.n < Polygon2::kCapacity) out.p[out.n++] = a;
      if ((fa >= 0.0f) != (fb >= 0.0f) && out.n < Polygon2::kCapacity) {
        const float t = fa / (fa - fb);  // fa and fb differ in sign, so fa - fb != 0
        out.p[out.n++] = a + t * (b - a);
      }
    }
    return out;
  };
  return clip(clip(in, lo, 1.0f), hi, -1.0f);
}

bool overlaps(const OcclusionSpan& a, float newMin, float newMax) { return newMin < a.max && newMax > a.min; }

}  // namespace

const char* toString(OcclusionReason r) {
  switch (r) {
    case OcclusionReason::Visible: return "visible";
    case OcclusionReason::FullyOccluded: return "fully_occluded";
    case OcclusionReason::SpansCover: return "spans_cover";
    case OcclusionReason::TargetAtEye: return "target_at_eye";
  }
  return "visible";
}

OcclusionTarget occlusionTargetFromBox(const OrientedBox& box, glm::vec3 eye) {
  validate(box, "occlusion target box");
  requireFinite(eye, "occlusion test eye");
  OcclusionTarget t;
  t.position = box.position;
  t.height = box.topY() - box.bottomY();
  const glm::vec3 c = box.centre();
  glm::vec2 dir(c.x - eye.x, c.z - eye.z);
  const float len = glm::length(dir);
  dir = len > kAtEye ? dir / len : glm::vec2(0.0f, 1.0f);
  const glm::vec2 across(dir.y, -dir.x);
  const Polygon2 fp = footprint(box);
  const glm::vec2 cc(c.x, c.z);
  float lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < fp.n; ++i) {
    const float d = glm::dot(fp.p[i] - cc, across);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  t.halfWidth = std::max(0.5f * (hi - lo), 1e-4f);
  return t;
}

OcclusionResult testOcclusion(glm::vec3 eye, const OcclusionTarget& target, std::span<const OrientedBox> occluders) {
  requireFinite(eye, "occlusion test eye");
  requireFinite(target.position, "occlusion target position");
  requireFinite(target.halfWidth, "occlusion target half width");
  requireFinite(target.height, "occlusion target height");
  if (!(target.halfWidth > 0.0f)) throw Error("occlusion target half width: must be > 0");
  if (target.height < 0.0f) throw Error("occlusion target height: must be >= 0");
  for (size_t i = 0; i < occluders.size(); ++i) {
    const std::string what = "occluder " + std::to_string(i);
    validate(occluders[i], what.c_str());
  }

  OcclusionResult r;
  const float w = target.halfWidth;
  r.halfWidth = w;
  glm::vec2 toTarget(target.position.x - eye.x, target.position.z - eye.z);
  const float L = glm::length(toTarget);
  r.length = L;
  if (L <= kAtEye) {
    r.reason = OcclusionReason::TargetAtEye;
    return r;
  }
  const glm::vec2 along = toTarget / L;
  // `across` is `along` turned so that looking along +z it points to +x.
  const SightFrame frame{glm::vec2(eye.x, eye.z), along, glm::vec2(along.y, -along.x)};
  const float targetTop = target.position.y + target.height;

  for (size_t i = 0; i < occluders.size(); ++i) {
    const OrientedBox& box = occluders[i];
    // Height test: a shorter occluder cannot hide the target.
    if (box.topY() < targetTop) continue;
    // Extreme points of the part of the footprint inside the region's length.
    Polygon2 fp = footprint(box);
    for (int k = 0; k < fp.n; ++k) fp.p[k] = frame.toLocal(fp.p[k]);
    const Polygon2 inside = clipToSlab(fp, 0.0f, L);
    if (inside.n == 0) continue;  // wholly behind the eye or beyond the target
    float mn = INFINITY, mx = -INFINITY;
    for (int k = 0; k < inside.n; ++k) {
      mn = std::min(mn, inside.p[k].y);
      mx = std::max(mx, inside.p[k].y);
    }
    // (a): wholly to one side of the region.
    if ((mn < -w && mx < -w) || (mn > w && mx > w)) continue;
    // (b): spans the whole region.
    if (mn < -w && mx > w) {
      r.occluded = true;
      r.reason = OcclusionReason::FullyOccluded;
      r.occluder = static_cast<int>(i);
      return r;
    }
    // (c), (d): a partial span, merged with every span it overlaps.
    OcclusionSpan span{mn, mx, {static_cast<int>(i)}};
    for (bool merged = true; merged;) {
      merged = false;
      for (size_t k = 0; k < r.spans.size(); ++k) {
        if (overlaps(r.spans[k], span.min, span.max)) {
          span.min = std::min(span.min, r.spans[k].min);
          span.max = std::max(span.max, r.spans[k].max);
          span.occluders.insert(span.occluders.end(), r.spans[k].occluders.begin(), r.spans[k].occluders.end());
          r.spans.erase(r.spans.begin() + static_cast<std::ptrdiff_t>(k));
          merged = true;
          break;
        }
      }
    }
    std::sort(span.occluders.begin(), span.occluders.end());
    r.spans.push_back(span);
    if (span.min < -w && span.max > w) {
      r.occluded = true;
      r.reason = OcclusionReason::SpansCover;
      r.cover = span;
      return r;
    }
  }
  return r;
}

std::string describe(const OcclusionResult& r, std::span<const std::string> names) {
  auto name = [&](int i) {
    if (i >= 0 && static_cast<size_t>(i) < names.size()) return names[i];
    return "occluder " + std::to_string(i);
  };
  switch (r.reason) {
    case OcclusionReason::Visible: return "visible";
    case OcclusionReason::TargetAtEye: return "visible (target at the eye)";
    case OcclusionReason::FullyOccluded: return "fully occluded by " + name(r.occluder);
    case OcclusionReason::SpansCover: {
      std::string s = "occluded by spans of ";
      for (size_t k = 0; k < r.cover.occluders.size(); ++k) s += (k ? ", " : "") + name(r.cover.occluders[k]);
      char buf[96];
      std::snprintf(buf, sizeof buf, " covering [%.2f, %.2f] m (region half width %.2f m)", r.cover.min, r.cover.max, r.halfWidth);
      return s + buf;
    }
  }
  return "visible";
}

}  // namespace gp::vision
