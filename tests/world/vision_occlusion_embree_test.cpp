// Cross-check of the thesis's occlusion test against Embree ray casts on random clear-cut scenes.
//
// Clear-cut, as the issue defines it: either an occluder taller than the target spans the whole
// region (+-w plus a 10 cm margin) somewhere between the eye and the target, or every occluder
// lies wholly outside the region. The thesis's test is a ground-plane test with a height
// comparison, while a ray cast is 3D: a blocker taller than the target but lower than the eye can
// be seen over. So the generated blockers are taller than both the target and the eye; then every
// ray from the eye to the target runs below the blocker's top, and the two tests must agree.
//
// The ray cast: rays from the eye to a 9 x 5 grid of points across the far end of the region
// (lateral -w..w, over the target's height). The target is visible if any ray reaches its point.
#include <embree3/rtcore.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "agents/random.h"
#include "world/vision/occlusion_test.h"

using namespace gp::vision;

namespace {

// Deterministic uniform numbers for the test (the kernel's keyed mix, fixed key).
struct TestRandom {
  uint64_t seed, draw = 0;
  float uniform(float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(gp::unitDouble(gp::keyedRandom(seed, 0x0cc1, 1, 0, draw++)));
  }
};

struct Sight {
  glm::vec2 origin, along, across;
  float L;
  glm::vec2 local(glm::vec2 p) const { return {glm::dot(p - origin, along), glm::dot(p - origin, across)}; }
  glm::vec2 world(float s, float d) const { return origin + s * along + d * across; }
};

struct Scene {
  glm::vec3 eye;
  OcclusionTarget target;
  std::vector<OrientedBox> occluders;
};

Polygon2 localFootprint(const OrientedBox& b, const Sight& s) {
  Polygon2 fp = footprint(b);
  for (int i = 0; i < fp.n; ++i) fp.p[i] = s.local(fp.p[i]);
  return fp;
}

// Lateral interval where the line s = s0 crosses a convex polygon given in (s, d); false if it misses.
bool crossSection(const Polygon2& fp, float s0, float& lo, float& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (int i = 0; i < fp.n; ++i) {
    const glm::vec2 a = fp.p[i], b = fp.p[(i + 1) % fp.n];
    if ((a.x - s0) * (b.x - s0) > 0.0f || a.x == b.x) continue;
    const float t = (s0 - a.x) / (b.x - a.x);
    const float d = a.y + t * (b.y - a.y);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return lo <= hi;
}

// Separating-axis test: does a convex polygon in (s, d) stay clear of the rectangle
// [0, L] x [-w, w] grown by `margin`?
bool whollyOutside(const Polygon2& fp, float L, float w, float margin) {
  float smin = INFINITY, smax = -INFINITY, dmin = INFINITY, dmax = -INFINITY;
  for (int i = 0; i < fp.n; ++i) {
    smin = std::min(smin, fp.p[i].x), smax = std::max(smax, fp.p[i].x);
    dmin = std::min(dmin, fp.p[i].y), dmax = std::max(dmax, fp.p[i].y);
  }
  if (smax < -margin || smin > L + margin || dmax < -w - margin || dmin > w + margin) return true;
  const glm::vec2 rect[4] = {{-margin, -w - margin}, {L + margin, -w - margin}, {L + margin, w + margin}, {-margin, w + margin}};
  for (int i = 0; i < fp.n; ++i) {
    const glm::vec2 e = fp.p[(i + 1) % fp.n] - fp.p[i];
    const glm::vec2 nrm(e.y, -e.x);
    float pmin = INFINITY, pmax = -INFINITY, rmin = INFINITY, rmax = -INFINITY;
    for (int k = 0; k < fp.n; ++k) pmin = std::min(pmin, glm::dot(nrm, fp.p[k])), pmax = std::max(pmax, glm::dot(nrm, fp.p[k]));
    for (const auto& r : rect) rmin = std::min(rmin, glm::dot(nrm, r)), rmax = std::max(rmax, glm::dot(nrm, r));
    if (pmax < rmin || rmax < pmin) return true;
  }
  return false;
}

OrientedBox randomBox(TestRandom& rng, const Sight& s, float sLo, float sHi, float dLo, float dHi, float hLo, float hHi,
                      float maxHalf) {
  const glm::vec2 p = s.world(rng.uniform(sLo, sHi), rng.uniform(dLo, dHi));
  const glm::vec3 half(rng.uniform(0.05f, maxHalf), 0.5f * rng.uniform(hLo, hHi), rng.uniform(0.05f, maxHalf));
  return OrientedBox::fromYaw(glm::vec3(p.x, 0.0f, p.y), rng.uniform(-180.0f, 180.0f), half);
}

// Eye, target and the line-of-sight frame shared by every kind of scene.
Scene baseScene(TestRandom& rng, Sight& s) {
  Scene sc;
  sc.eye = glm::vec3(rng.uniform(-10, 10), rng.uniform(1.0f, 1.8f), rng.uniform(-10, 10));
  const float yaw = glm::radians(rng.uniform(-180, 180));
  const float dist = rng.uniform(3.0f, 25.0f);
  const glm::vec2 dir(std::sin(yaw), std::cos(yaw));
  const glm::vec2 tp = glm::vec2(sc.eye.x, sc.eye.z) + dist * dir;
  const OrientedBox tbox = OrientedBox::fromYaw(glm::vec3(tp.x, 0.0f, tp.y), rng.uniform(-180, 180),
                                                glm::vec3(rng.uniform(0.1f, 1.2f), 0.5f * rng.uniform(0.3f, 2.5f), rng.uniform(0.1f, 1.2f)));
  sc.target = occlusionTargetFromBox(tbox, sc.eye);
  s.origin = glm::vec2(sc.eye.x, sc.eye.z);
  s.along = dir;
  s.across = glm::vec2(dir.y, -dir.x);
  s.L = dist;
  return sc;
}

// A blocker taller than the target and the eye whose cross-section at its centre covers [dLo, dHi]
// and whose footprint lies between the eye and the target. `partialBelow`: its clipped lateral
// extent must also stay on one side, min > -w (for +1) or max < w (for -1); 0 for no such demand.
bool makeBlocker(TestRandom& rng, const Scene& sc, const Sight& s, float dLo, float dHi, int partialBelow, float centreD,
                 OrientedBox& out) {
  const float w = sc.target.halfWidth;
  const float minTop = std::max(sc.eye.y, sc.target.position.y + sc.target.height) + 0.1f;
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const float s0 = rng.uniform(0.2f * s.L, 0.8f * s.L);
    const glm::vec2 p = s.world(s0, centreD + rng.uniform(-0.3f, 0.3f));
    const glm::vec3 half(rng.uniform(0.05f, w + 3.0f), 0.5f * rng.uniform(minTop, minTop + 3.0f), rng.uniform(0.05f, w + 3.0f));
    const OrientedBox b = OrientedBox::fromYaw(glm::vec3(p.x, 0.0f, p.y), rng.uniform(-180, 180), half);
    const Polygon2 fp = localFootprint(b, s);
    float smin = INFINITY, smax = -INFINITY, dmin = INFINITY, dmax = -INFINITY;
    for (int i = 0; i < fp.n; ++i) {
      smin = std::min(smin, fp.p[i].x), smax = std::max(smax, fp.p[i].x);
      dmin = std::min(dmin, fp.p[i].y), dmax = std::max(dmax, fp.p[i].y);
    }
    if (smin < 0.05f || smax > s.L - 0.05f) continue;
    float lo, hi;
    if (!crossSection(fp, s0, lo, hi) || lo > dLo || hi < dHi) continue;
    if (partialBelow > 0 && !(dmin > -w)) continue;
    if (partialBelow < 0 && !(dmax < w)) continue;
    out = b;
    return true;
  }
  return false;
}

// Embree: visible if any of the rays from the eye to the 9 x 5 grid reaches its point.
bool embreeVisible(RTCDevice dev, const Scene& sc, const Sight& s) {
  RTCScene scene = rtcNewScene(dev);
  for (const OrientedBox& b : sc.occluders) {
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, 8));
    const auto c = b.corners();
    for (int i = 0; i < 8; ++i) v[3 * i] = c[i].x, v[3 * i + 1] = c[i].y, v[3 * i + 2] = c[i].z;
    // Corner i has x from bit 0, y from bit 1, z from bit 2.
    static const unsigned faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, 12));
    for (int f = 0; f < 6; ++f) {
      const unsigned* q = faces[f];
      idx[6 * f + 0] = q[0], idx[6 * f + 1] = q[1], idx[6 * f + 2] = q[2];
      idx[6 * f + 3] = q[0], idx[6 * f + 4] = q[2], idx[6 * f + 5] = q[3];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(scene);
  bool visible = false;
  const float w = sc.target.halfWidth;
  for (int i = 0; i < 9 && !visible; ++i) {
    for (int j = 0; j < 5 && !visible; ++j) {
      const glm::vec2 g = s.world(s.L, -w + 2.0f * w * i / 8.0f);
      const float y = sc.target.position.y + sc.target.height * (0.05f + 0.9f * j / 4.0f);
      const glm::vec3 to(g.x, y, g.y);
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      RTCRayHit rh{};
      rh.ray.org_x = sc.eye.x, rh.ray.org_y = sc.eye.y, rh.ray.org_z = sc.eye.z;
      const glm::vec3 d = to - sc.eye;
      rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = 1.0f;  // the direction is unnormalised: t = 1 is the grid point
      rh.ray.mask = ~0u;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) visible = true;
    }
  }
  rtcReleaseScene(scene);
  return visible;
}

}  // namespace

TEST(VisionOcclusionEmbree, AgreesOnRandomClearCutScenes) {
  RTCDevice dev = rtcNewDevice("threads=1");
  ASSERT_NE(dev, nullptr);
  TestRandom rng{20010601};
  int agree = 0, total = 0, occludedCases = 0, visibleCases = 0, jointCases = 0, nearMisses = 0, beyond = 0;
  const int perKind = 600;
  for (int kind = 0; kind < 3; ++kind) {
    for (int n = 0; n < (kind == 2 ? 300 : perKind); ++n) {
      Sight s{};
      Scene sc = baseScene(rng, s);
      const float w = sc.target.halfWidth;
      bool expectOccluded = false;
      if (kind == 0) {
        // One blocker across the whole region (+-w + 10 cm), among random others anywhere.
        OrientedBox blocker;
        ASSERT_TRUE(makeBlocker(rng, sc, s, -w - 0.1f, w + 0.1f, 0, 0.0f, blocker));
        const int others = static_cast<int>(rng.uniform(0.0f, 4.0f));
        for (int k = 0; k < others; ++k)
          sc.occluders.push_back(randomBox(rng, s, -3.0f, s.L + 3.0f, -6.0f, 6.0f, 0.2f, 4.0f, 2.0f));
        sc.occluders.insert(sc.occluders.begin() + static_cast<int>(rng.uniform(0.0f, others + 0.999f)), blocker);
        expectOccluded = true;
        ++occludedCases;
      } else if (kind == 1) {
        // Every occluder wholly outside the region: near misses beside it, walls behind the eye
        // or beyond the target, tall or short.
        const int count = 1 + static_cast<int>(rng.uniform(0.0f, 5.999f));
        while (static_cast<int>(sc.occluders.size()) < count) {
          OrientedBox b = randomBox(rng, s, -4.0f, s.L + 4.0f, -4.0f, 4.0f, 0.2f, 4.0f, 2.5f);
          const Polygon2 fp = localFootprint(b, s);
          if (!whollyOutside(fp, s.L, w, 0.02f)) continue;
          float dmin = INFINITY, dmax = -INFINITY, smin = INFINITY, smax = -INFINITY;
          for (int i = 0; i < fp.n; ++i)
            dmin = std::min(dmin, fp.p[i].y), dmax = std::max(dmax, fp.p[i].y), smin = std::min(smin, fp.p[i].x),
            smax = std::max(smax, fp.p[i].x);
          if (dmin < w + 0.5f && dmax > -w - 0.5f) ++nearMisses;        // within 0.5 m of the region's side
          if (dmin < -w && dmax > w && (smin > s.L || smax < 0.0f)) ++beyond;  // across the line, outside its length
          sc.occluders.push_back(b);
        }
        ++visibleCases;
      } else {
        // Figure 3.4 generalised: two partial blockers whose spans overlap and together cover it.
        OrientedBox left, right;
        ASSERT_TRUE(makeBlocker(rng, sc, s, -w - 0.1f, 0.05f, -1, -0.5f * w, left));
        ASSERT_TRUE(makeBlocker(rng, sc, s, -0.05f, w + 0.1f, +1, 0.5f * w, right));
        sc.occluders = {left, right};
        expectOccluded = true;
        ++jointCases;
      }
      const OcclusionResult r = testOcclusion(sc.eye, sc.target, sc.occluders);
      const bool rayVisible = embreeVisible(dev, sc, s);
      ++total;
      if (r.occluded == expectOccluded && rayVisible == !expectOccluded) {
        ++agree;
      } else {
        ADD_FAILURE() << "scene " << total << " (kind " << kind << "): thesis test says " << describe(r)
                      << ", rays say " << (rayVisible ? "visible" : "occluded");
      }
      if (kind == 2) {
        EXPECT_EQ(r.reason, gp::vision::OcclusionReason::SpansCover);
      }
    }
  }
  rtcReleaseDevice(dev);
  EXPECT_EQ(agree, total);
  EXPECT_GE(occludedCases + visibleCases, 1000);
  // The visible scenes must not be trivially empty: many occluders pass close to the region or
  // cross the line of sight outside its length (which only the region's length test rejects).
  EXPECT_GT(nearMisses, 300);
  EXPECT_GT(beyond, 30);
  RecordProperty("clear_cut_scenes", occludedCases + visibleCases);
  RecordProperty("joint_span_scenes", jointCases);
}
