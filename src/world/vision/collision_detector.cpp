#include "world/vision/collision_detector.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"
#include "world/floor_plane.h"

namespace gp::vision {

namespace {

void validate(const ViewerState& v, const char* what) {
  requireFinite(v.eye, what);
  requireFinite(v.headingYawDeg, what);
  requireFinite(v.velocity, what);
}

void validate(const CollisionParams& p) {
  requireFinite(p.sameAngleDeg, "collision params: same_angle");
  requireFinite(p.largeObjectAngleDeg, "collision params: large_object_angle");
  requireFinite(p.peperLimit, "collision params: peper_limit");
  if (p.sameAngleDeg < 0.0f || p.sameAngleDeg > 45.0f) throw Error("collision params: same_angle must be in [0, 45] degrees");
  if (p.largeObjectAngleDeg < 0.0f || p.largeObjectAngleDeg > 180.0f)
    throw Error("collision params: large_object_angle must be in [0, 180] degrees");
  if (p.peperLimit < 0.0f || p.peperLimit > 10.0f) throw Error("collision params: peper_limit must be in [0, 10]");
}

// Decides from the centre's bearing change once the object is known to be approaching and not
// on a collision course.
CollisionVerdict passSide(float bearingStart, float change) {
  return bearingStart * change < 0.0f || bearingStart == 0.0f ? CollisionVerdict::PassInFront : CollisionVerdict::PassBehind;
}

bool insideConvex(const Polygon2& poly, glm::vec2 p) {
  for (int i = 0; i < poly.n; ++i) {
    const glm::vec2 a = poly.p[i], b = poly.p[(i + 1) % poly.n];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0.0f) return false;  // CCW: inside is on the left
  }
  return poly.n > 0;
}

glm::vec2 nearestOnPolygon(const Polygon2& poly, glm::vec2 p) {
  glm::vec2 best = poly.p[0];
  float bestD = INFINITY;
  for (int i = 0; i < poly.n; ++i) {
    const glm::vec2 a = poly.p[i], e = poly.p[(i + 1) % poly.n] - a;
    const float ee = glm::dot(e, e);
    const float t = ee > 0.0f ? std::clamp(glm::dot(p - a, e) / ee, 0.0f, 1.0f) : 0.0f;
    const glm::vec2 q = a + t * e;
    const float d = glm::dot(p - q, p - q);
    if (d < bestD) bestD = d, best = q;
  }
  return best;
}

}  // namespace

const char* toString(CollisionVerdict v) {
  switch (v) {
    case CollisionVerdict::Collision: return "collision";
    case CollisionVerdict::PassInFront: return "pass_in_front";
    case CollisionVerdict::PassBehind: return "pass_behind";
    case CollisionVerdict::NotApproaching: return "not_approaching";
    case CollisionVerdict::InContact: return "in_contact";
  }
  return "not_approaching";
}

float bearingDeg(glm::vec3 eye, float headingYawDeg, glm::vec3 target) {
  requireFinite(eye, "bearing: eye");
  requireFinite(headingYawDeg, "bearing: heading");
  requireFinite(target, "bearing: target");
  const glm::vec2 d = xz(target) - xz(eye);
  if (glm::dot(d, d) <= kContactDistance * kContactDistance) return 0.0f;
  return wrapDegrees(yawOfDeg(d) - headingYawDeg);
}

CollisionJudgement judgeCollision(const ViewerState& start, const ViewerState& end, const PointState& objectStart,
                                  const PointState& objectEnd, const CollisionParams& params) {
  validate(start, "collision detector: viewer at fixation start");
  validate(end, "collision detector: viewer at fixation end");
  requireFinite(objectStart.position, "collision detector: object at fixation start");
  requireFinite(objectEnd.position, "collision detector: object at fixation end");
  requireFinite(objectEnd.velocity, "collision detector: object velocity");
  validate(params);
  CollisionJudgement j;
  j.ttc = timeToContact(flat(xz(end.eye)), flat(xz(end.velocity)), flat(xz(objectEnd.position)), flat(xz(objectEnd.velocity)));
  const float d0 = glm::length(xz(objectStart.position) - xz(start.eye));
  if (d0 <= kContactDistance || j.ttc.distance <= kContactDistance) {
    j.verdict = CollisionVerdict::InContact;
    return j;
  }
  j.bearingStartDeg = bearingDeg(start.eye, start.headingYawDeg, objectStart.position);
  j.bearingEndDeg = bearingDeg(end.eye, end.headingYawDeg, objectEnd.position);
  j.bearingChangeDeg = wrapDegrees(j.bearingEndDeg - j.bearingStartDeg);
  if (!j.ttc.seconds || *j.ttc.seconds <= 0.0f) {
    j.verdict = CollisionVerdict::NotApproaching;
  } else if (std::abs(j.bearingChangeDeg) <= params.sameAngleDeg) {
    j.verdict = CollisionVerdict::Collision;
  } else {
    j.verdict = passSide(j.bearingStartDeg, j.bearingChangeDeg);
  }
  return j;
}

CollisionJudgement judgeCollision(const ViewerState& start, const ViewerState& end, const OrientedBox& boxStart,
                                  const OrientedBox& boxEnd, glm::vec3 boxVelocity, const CollisionParams& params) {
  validate(start, "collision detector: viewer at fixation start");
  validate(end, "collision detector: viewer at fixation end");
  validate(boxStart, "collision detector: box at fixation start");
  validate(boxEnd, "collision detector: box at fixation end");
  requireFinite(boxVelocity, "collision detector: box velocity");
  validate(params);
  CollisionJudgement j;
  const Polygon2 fp0 = footprint(boxStart), fp1 = footprint(boxEnd);
  const glm::vec2 e0 = xz(start.eye), e1 = xz(end.eye);
  if (insideConvex(fp0, e0) || insideConvex(fp1, e1)) {
    j.verdict = CollisionVerdict::InContact;
    j.ttc.seconds = 0.0f;
    return j;
  }
  const glm::vec2 nearest = nearestOnPolygon(fp1, e1);
  j.ttc = timeToContact(flat(e1), flat(xz(end.velocity)), flat(nearest), flat(xz(boxVelocity)));

  // The centre's bearing, for the small-object test and to say on which side it passes.
  j.bearingStartDeg = bearingDeg(start.eye, start.headingYawDeg, boxStart.centre());
  j.bearingEndDeg = bearingDeg(end.eye, end.headingYawDeg, boxEnd.centre());
  j.bearingChangeDeg = wrapDegrees(j.bearingEndDeg - j.bearingStartDeg);

  // Extreme points: the corners of lowest and highest bearing at the start, followed to the end.
  const auto c0 = boxStart.corners(), c1 = boxEnd.corners();
  const float centreYaw = yawOfDeg(xz(boxStart.centre()) - e0);
  int lo = 0, hi = 0;
  float aLo = INFINITY, aHi = -INFINITY;
  for (int i = 0; i < 8; ++i) {
    const float a = wrapDegrees(yawOfDeg(xz(c0[i]) - e0) - centreYaw);
    if (a < aLo) aLo = a, lo = i;
    if (a > aHi) aHi = a, hi = i;
  }
  const float bLo0 = bearingDeg(start.eye, start.headingYawDeg, c0[lo]);
  const float bHi0 = bearingDeg(start.eye, start.headingYawDeg, c0[hi]);
  const float bLo1 = bearingDeg(end.eye, end.headingYawDeg, c1[lo]);
  const float bHi1 = bearingDeg(end.eye, end.headingYawDeg, c1[hi]);
  j.subtendedStartDeg = aHi - aLo;
  j.subtendedEndDeg = wrapDegrees(bHi1 - bLo1);
  if (j.subtendedEndDeg < 0.0f) j.subtendedEndDeg += 360.0f;  // the corners swapped sides: wider than 180
  j.extremeChangeDeg[0] = wrapDegrees(bLo1 - bLo0);
  j.extremeChangeDeg[1] = wrapDegrees(bHi1 - bHi0);
  j.largeObject = j.subtendedStartDeg > params.largeObjectAngleDeg;

  if (!j.ttc.seconds || *j.ttc.seconds <= 0.0f) {
    j.verdict = CollisionVerdict::NotApproaching;
    return j;
  }
  bool collides = false;
  if (!j.largeObject) {
    collides = std::abs(j.bearingChangeDeg) <= params.sameAngleDeg;
  } else if (params.largeTest == LargeObjectTest::ExtremePoints) {
    // Opposite signs (or an extreme point exactly on a constant bearing): some point between
    // them keeps a constant bearing. No tolerance here: a corner whose bearing barely moves is a
    // near miss at that corner, not a hit.
    collides = j.extremeChangeDeg[0] * j.extremeChangeDeg[1] <= 0.0f;
  } else {
    // The object's visual direction is the middle of its extreme points.
    const float growth = j.subtendedEndDeg - j.subtendedStartDeg;
    const float directionChange = 0.5f * (j.extremeChangeDeg[0] + j.extremeChangeDeg[1]);
    if (growth > 1e-6f) {
      j.peperRatio = directionChange / growth;
      collides = std::abs(*j.peperRatio) < params.peperLimit;
    }
  }
  j.verdict = collides ? CollisionVerdict::Collision : passSide(j.bearingStartDeg, j.bearingChangeDeg);
  return j;
}

}  // namespace gp::vision
