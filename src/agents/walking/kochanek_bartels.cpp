#include "agents/walking/kochanek_bartels.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

KochanekBartelsSpline::KochanekBartelsSpline(std::vector<glm::vec2> points, KochanekBartelsParams p) {
  setParams(p);
  setPoints(std::move(points));
}

void KochanekBartelsSpline::setParams(KochanekBartelsParams p) {
  auto c = [](float v) { return std::isfinite(v) ? std::clamp(v, -1.0f, 1.0f) : 0.0f; };
  params_ = {c(p.tension), c(p.continuity), c(p.bias)};
  tangents();
}

void KochanekBartelsSpline::setPoints(std::vector<glm::vec2> points) {
  std::vector<glm::vec2> q;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y))
      throw Error("spline: control point " + std::to_string(i) + " is not finite");
    if (!q.empty() && glm::length(points[i] - q.back()) < 1e-4f) continue;
    q.push_back(points[i]);
  }
  pts_ = std::move(q);
  tangents();
}

void KochanekBartelsSpline::tangents() {
  nearest_.valid = false;
  const size_t n = pts_.size();
  out_.assign(n, glm::vec2(0.0f));
  in_.assign(n, glm::vec2(0.0f));
  if (n < 2) return;
  const float t = params_.tension, c = params_.continuity, b = params_.bias;
  for (size_t i = 0; i < n; ++i) {
    // Ends: a reflected neighbour, so the end tangent follows the first/last chord.
    const glm::vec2 prev = i > 0 ? pts_[i - 1] : 2.0f * pts_[0] - pts_[1];
    const glm::vec2 next = i + 1 < n ? pts_[i + 1] : 2.0f * pts_[n - 1] - pts_[n - 2];
    const glm::vec2 a = pts_[i] - prev, d = next - pts_[i];
    out_[i] = 0.5f * (1 - t) * ((1 + b) * (1 - c) * a + (1 - b) * (1 + c) * d);
    in_[i] = 0.5f * (1 - t) * ((1 + b) * (1 + c) * a + (1 - b) * (1 - c) * d);
  }
}

namespace {
void segment(float t, size_t n, size_t& i, float& u) {
  const float m = static_cast<float>(n - 1);
  t = std::isfinite(t) ? std::clamp(t, 0.0f, m) : 0.0f;
  i = std::min(static_cast<size_t>(t), n - 2);
  u = t - static_cast<float>(i);
}
}  // namespace

glm::vec2 KochanekBartelsSpline::point(float t) const {
  if (pts_.empty()) return glm::vec2(0.0f);
  if (pts_.size() == 1) return pts_[0];
  size_t i;
  float u;
  segment(t, pts_.size(), i, u);
  const float u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * pts_[i] + (u3 - 2 * u2 + u) * out_[i] + (-2 * u3 + 3 * u2) * pts_[i + 1] +
         (u3 - u2) * in_[i + 1];
}

glm::vec2 KochanekBartelsSpline::derivative(float t) const {
  if (pts_.size() < 2) return glm::vec2(0.0f);
  size_t i;
  float u;
  segment(t, pts_.size(), i, u);
  const float u2 = u * u;
  return (6 * u2 - 6 * u) * pts_[i] + (3 * u2 - 4 * u + 1) * out_[i] + (-6 * u2 + 6 * u) * pts_[i + 1] +
         (3 * u2 - 2 * u) * in_[i + 1];
}

float KochanekBartelsSpline::arcLength(float t0, float t1) const {
  if (pts_.size() < 2) return 0.0f;
  if (t1 < t0) return -arcLength(t1, t0);
  const float m = maxParameter();
  t0 = std::clamp(t0, 0.0f, m);
  t1 = std::clamp(t1, 0.0f, m);
  // 5-point Gauss-Legendre on each quarter of each unit segment.
  static const float x[5] = {0.0f, -0.5384693101f, 0.5384693101f, -0.9061798459f, 0.9061798459f};
  static const float w[5] = {0.5688888889f, 0.4786286705f, 0.4786286705f, 0.2369268851f, 0.2369268851f};
  float sum = 0.0f;
  float a = t0;
  while (a < t1 - 1e-7f) {
    const float b = std::min(t1, std::floor(a * 4.0f + 1e-5f) / 4.0f + 0.25f);
    const float h = 0.5f * (b - a), mid = 0.5f * (a + b);
    for (int k = 0; k < 5; ++k) sum += w[k] * h * speed(mid + h * x[k]);
    a = b;
  }
  return sum;
}

float KochanekBartelsSpline::nearestParameter(glm::vec2 p, float t0, float t1) const {
  if (nearest_.valid && nearest_.p == p && nearest_.t0 == t0 && nearest_.t1 == t1) return nearest_.t;
  const float t = nearestSearch(p, t0, t1);
  nearest_ = Nearest{true, p, t0, t1, t};
  return t;
}

float KochanekBartelsSpline::nearestSearch(glm::vec2 p, float t0, float t1) const {
  const float m = maxParameter();
  t0 = std::clamp(std::isfinite(t0) ? t0 : 0.0f, 0.0f, m);
  t1 = std::clamp(std::isfinite(t1) ? t1 : m, 0.0f, m);
  if (t1 <= t0) return t0;
  const int n = std::max(8, static_cast<int>((t1 - t0) * 32.0f));
  const size_t segs = pts_.size() - 1;
  // point(t) written out here (the same operations in the same order, so the same bits): an
  // out-of-line call with its emptiness and finiteness tests per sample, in a search that runs
  // once per walking actor per frame. t is finite here (t0, t1 are); a last sample rounded past m
  // is clamped as point() would.
  auto d2 = [&](float t) {
    t = std::clamp(t, 0.0f, m);
    const size_t i = std::min(static_cast<size_t>(t), segs - 1);
    const float u = t - static_cast<float>(i);
    const float u2 = u * u, u3 = u2 * u;
    const glm::vec2 q = (2 * u3 - 3 * u2 + 1) * pts_[i] + (u3 - 2 * u2 + u) * out_[i] + (-2 * u3 + 3 * u2) * pts_[i + 1] +
                        (u3 - u2) * in_[i + 1];
    const glm::vec2 d = q - p;
    return glm::dot(d, d);
  };
  // A segment's curve lies in the convex hull of its Bezier points (p_i, p_i + out_i / 3,
  // p_i+1 - in_i+1 / 3, p_i+1), so a segment whose hull's bounding box is farther than the best
  // sample so far cannot hold a nearer one and its samples are skipped: the same samples win as
  // with every one taken (squared distances order as distances do), at a fraction of the cost.
  float best = t0, bd = 1e30f;
  size_t seg = segs;  // the segment whose box was last tested
  bool skip = false;
  auto sampleAt = [&](int i) { return t0 + (t1 - t0) * static_cast<float>(i) / static_cast<float>(n); };
  auto segmentOf = [&](float t) { return std::min(static_cast<size_t>(t), segs - 1); };
  for (int i = 0; i <= n; ++i) {
    const float t = sampleAt(i);
    const size_t sg = segmentOf(t);
    if (sg != seg) {
      seg = sg;
      const glm::vec2 q[4] = {pts_[sg], pts_[sg] + out_[sg] / 3.0f, pts_[sg + 1] - in_[sg + 1] / 3.0f, pts_[sg + 1]};
      glm::vec2 lo = q[0], hi = q[0];
      for (const glm::vec2& c : q) lo = glm::min(lo, c), hi = glm::max(hi, c);
      const glm::vec2 out = glm::max(glm::max(lo - p, p - hi), glm::vec2(0.0f));
      skip = glm::dot(out, out) > bd * 1.0001f + 1e-8f;
    }
    if (skip) {
      // The rest of a skipped segment's samples are skipped too: go straight to the first sample
      // beyond it (the sample parameters never fall as i rises, so "still in segment sg" holds for
      // a run of i and a bisection finds its end) instead of stepping through them one at a time.
      int lo = i + 1, hi = n + 1;
      while (lo < hi) {
        const int mid = lo + (hi - lo) / 2;
        if (segmentOf(sampleAt(mid)) == sg) lo = mid + 1;
        else hi = mid;
      }
      i = lo - 1;
      continue;
    }
    const float d = d2(t);
    if (d < bd) bd = d, best = t;
  }
  float h = (t1 - t0) / static_cast<float>(n);
  for (int it = 0; it < 20; ++it) {  // golden-free bisection refinement
    h *= 0.5f;
    for (float c : {best - h, best + h}) {
      c = std::clamp(c, t0, t1);
      const float d = d2(c);
      if (d < bd) bd = d, best = c;
    }
  }
  return best;
}

}  // namespace gp
