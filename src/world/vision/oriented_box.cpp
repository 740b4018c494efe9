#include "world/vision/oriented_box.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "comms/error.h"

namespace gp::vision {

OrientedBox OrientedBox::fromYaw(glm::vec3 position, float yawDeg, glm::vec3 halfExtents) {
  OrientedBox b;
  b.position = position;
  b.orientation = glm::angleAxis(glm::radians(yawDeg), glm::vec3(0.0f, 1.0f, 0.0f));
  b.halfExtents = halfExtents;
  return b;
}

std::array<glm::vec3, 8> OrientedBox::corners() const {
  std::array<glm::vec3, 8> c{};
  const glm::vec3& h = halfExtents;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 local((i & 1) ? h.x : -h.x, (i & 2) ? 2.0f * h.y : 0.0f, (i & 4) ? h.z : -h.z);
    c[i] = position + orientation * local;
  }
  return c;
}

glm::vec3 OrientedBox::centre() const { return position + orientation * glm::vec3(0.0f, halfExtents.y, 0.0f); }

float OrientedBox::bottomY() const {
  float y = INFINITY;
  for (const glm::vec3& c : corners()) y = std::min(y, c.y);
  return y;
}

float OrientedBox::topY() const {
  float y = -INFINITY;
  for (const glm::vec3& c : corners()) y = std::max(y, c.y);
  return y;
}

void requireFinite(float v, const char* what) {
  if (!std::isfinite(v)) throw Error(std::string(what) + ": not a finite number");
}

void requireFinite(glm::vec3 v, const char* what) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw Error(std::string(what) + ": has a NaN or infinite component");
}

void validate(const OrientedBox& box, const char* what) {
  requireFinite(box.position, what);
  const glm::quat& q = box.orientation;
  if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
    throw Error(std::string(what) + ": orientation has a NaN or infinite component");
  const float len = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (std::abs(len - 1.0f) > 1e-3f) throw Error(std::string(what) + ": orientation is not a unit quaternion");
  requireFinite(box.halfExtents, what);
  if (!(box.halfExtents.x > 0.0f && box.halfExtents.y > 0.0f && box.halfExtents.z > 0.0f))
    throw Error(std::string(what) + ": zero-size box (every half extent must be > 0)");
}

namespace {
float cross2(glm::vec2 o, glm::vec2 a, glm::vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
}  // namespace

Polygon2 footprint(const OrientedBox& box) {
  // Andrew's monotone chain over the 8 projected corners; at most 6 survive.
  std::array<glm::vec2, 8> pts{};
  const auto c = box.corners();
  for (int i = 0; i < 8; ++i) pts[i] = glm::vec2(c[i].x, c[i].z);
  std::sort(pts.begin(), pts.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::array<glm::vec2, 17> h{};
  int k = 0;
  for (int i = 0; i < 8; ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], pts[i]) <= 0.0f) --k;
    h[k++] = pts[i];
  }
  for (int i = 6, t = k + 1; i >= 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], pts[i]) <= 0.0f) --k;
    h[k++] = pts[i];
  }
  Polygon2 poly;
  poly.n = std::max(0, k - 1);
  for (int i = 0; i < poly.n; ++i) poly.p[i] = h[i];
  return poly;
}

float wrapDegrees(float deg) {
  if (!std::isfinite(deg)) return 0.0f;
  float r = std::fmod(deg, 360.0f);
  if (r > 180.0f) r -= 360.0f;
  if (r <= -180.0f) r += 360.0f;
  return r;
}

float yawOfDeg(glm::vec2 d) {
  if (d.x == 0.0f && d.y == 0.0f) return 0.0f;
  return glm::degrees(std::atan2(d.x, d.y));
}

}  // namespace gp::vision
