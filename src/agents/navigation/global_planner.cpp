#include "agents/navigation/global_planner.h"

#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <Recast.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/gtc/quaternion.hpp>

#include "comms/error.h"
#include "world/world.h"

namespace gp {

namespace {

constexpr unsigned short kWalkFlag = 1;
constexpr int kMaxPolys = 4096;
constexpr float kFloorTolerance = 0.2f;  // m, polygons higher than this are tops of obstacles

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string pt(glm::vec2 p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.2f, %.2f)", p.x, p.y);
  return b;
}

void check(float v, float lo, float hi, const char* name) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw Error(std::string("global planner: ") + name + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                ", " + std::to_string(hi) + "]");
}

// Frees Recast's build intermediates on every path out.
struct RecastScratch {
  rcHeightfield* hf = nullptr;
  rcCompactHeightfield* chf = nullptr;
  rcContourSet* cset = nullptr;
  rcPolyMesh* pmesh = nullptr;
  rcPolyMeshDetail* dmesh = nullptr;
  ~RecastScratch() {
    rcFreeHeightField(hf);
    rcFreeCompactHeightfield(chf);
    rcFreeContourSet(cset);
    rcFreePolyMesh(pmesh);
    rcFreePolyMeshDetail(dmesh);
  }
};

// Convex hull of the vertices on the floor plane (monotone chain), counter-clockwise.
std::vector<glm::vec2> footprintHull(const std::vector<glm::vec3>& vs) {
  std::vector<glm::vec2> p;
  p.reserve(vs.size());
  for (const auto& v : vs) p.emplace_back(v.x, v.z);
  std::sort(p.begin(), p.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](glm::vec2 o, glm::vec2 a, glm::vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::vector<glm::vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

void GlobalPlanner::Deleter::operator()(dtNavMesh* m) const { dtFreeNavMesh(m); }
void GlobalPlanner::Deleter::operator()(dtNavMeshQuery* q) const { dtFreeNavMeshQuery(q); }

GlobalPlanner::GlobalPlanner(GlobalPlanner&&) noexcept = default;
GlobalPlanner& GlobalPlanner::operator=(GlobalPlanner&&) noexcept = default;
GlobalPlanner::~GlobalPlanner() = default;

NavObstacle NavObstacle::box(const std::string& id, glm::vec3 base, glm::vec3 size, float yawDeg) {
  NavObstacle o;
  o.id = id;
  const glm::quat q = glm::angleAxis(glm::radians(yawDeg), glm::vec3(0, 1, 0));
  const glm::vec3 h = 0.5f * size;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 c((i & 1) ? h.x : -h.x, (i & 2) ? size.y : 0.0f, (i & 4) ? h.z : -h.z);
    o.vertices.push_back(base + q * c);
  }
  // Outward-facing triangles (counter-clockwise seen from outside).
  const uint32_t f[12][3] = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                             {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
  for (const auto& t : f) o.indices.insert(o.indices.end(), {t[0], t[1], t[2]});
  return o;
}

std::vector<NavObstacle> GlobalPlanner::staticObstacles(const World& w, const GlobalPlannerParams& p) {
  std::vector<NavObstacle> out;
  for (const PhysicalObject* o : w.all()) {
    const bool blocks = *o->avoid.ptr() || (p.includeOccluding && *o->occluding.ptr());
    if (!blocks || *o->moving.ptr() || *o->person.ptr() || !o->mesh()) continue;
    const glm::vec3 lo = *o->bboxMin.ptr(), hi = *o->bboxMax.ptr();
    if (hi.y - lo.y < p.minObstacleHeight) continue;
    NavObstacle n;
    n.id = o->id();
    const glm::mat4 m = o->transform();
    for (const auto& v : o->mesh()->positions) n.vertices.push_back(glm::vec3(m * glm::vec4(v, 1.0f)));
    n.indices = o->mesh()->indices;
    out.push_back(std::move(n));
  }
  return out;
}

GlobalPlanner GlobalPlanner::fromWorld(const World& w, const GlobalPlannerParams& p) {
  return build(staticObstacles(w, p), p);
}

GlobalPlanner GlobalPlanner::build(const std::vector<NavObstacle>& obstacles, const GlobalPlannerParams& p) {
  const auto t0 = std::chrono::steady_clock::now();
  check(p.agentRadius, 0.05f, 5.0f, "agentRadius");
  check(p.agentHeight, 0.5f, 5.0f, "agentHeight");
  check(p.maxClimb, 0.0f, 1.0f, "maxClimb");
  if (p.cellSize != 0.0f) check(p.cellSize, 0.01f, 1.0f, "cellSize");
  check(p.cellHeight, 0.01f, 0.5f, "cellHeight");
  check(p.margin, 0.0f, 1000.0f, "margin");

  // The triangles: a floor quad at y = 0 under everything, then the obstacles.
  std::vector<float> verts;
  std::vector<int> tris;
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const auto& o : obstacles) {
    for (const auto& v : o.vertices) {
      if (!finite3(v)) throw Error("global planner: obstacle '" + o.id + "' has a non-finite vertex");
      lo = glm::min(lo, glm::vec2(v.x, v.z));
      hi = glm::max(hi, glm::vec2(v.x, v.z));
    }
    if (o.indices.size() % 3 != 0) throw Error("global planner: obstacle '" + o.id + "': indices are not triangles");
    for (uint32_t i : o.indices)
      if (i >= o.vertices.size())
        throw Error("global planner: obstacle '" + o.id + "': index " + std::to_string(i) + " out of range");
  }
  if (p.useBounds) {
    if (!(p.boundsMax.x > p.boundsMin.x && p.boundsMax.y > p.boundsMin.y) || !std::isfinite(p.boundsMin.x) ||
        !std::isfinite(p.boundsMin.y) || !std::isfinite(p.boundsMax.x) || !std::isfinite(p.boundsMax.y))
      throw Error("global planner: bounds are empty or not finite");
    lo = p.boundsMin;
    hi = p.boundsMax;
  } else if (obstacles.empty() || lo.x > hi.x) {
    lo = glm::vec2(-p.margin);
    hi = glm::vec2(p.margin);
  } else {
    lo -= glm::vec2(p.margin);
    hi += glm::vec2(p.margin);
  }
  const float cs = p.cellSize > 0 ? p.cellSize : p.agentRadius / 3.0f;
  const float w = (hi.x - lo.x) / cs, d = (hi.y - lo.y) / cs;
  if (!(w > 1 && d > 1) || w * d > 64e6f)
    throw Error("global planner: floor " + pt(lo) + " to " + pt(hi) + " at " + std::to_string(cs) +
                " m cells is empty or larger than 64 million cells");
  const float floorVerts[] = {lo.x, 0, lo.y, hi.x, 0, lo.y, hi.x, 0, hi.y, lo.x, 0, hi.y};
  verts.assign(floorVerts, floorVerts + 12);
  tris = {0, 2, 1, 0, 3, 2};  // Recast takes counter-clockwise seen from above as up-facing
  float top = p.agentHeight;
  for (const auto& o : obstacles) {
    const int base = static_cast<int>(verts.size() / 3);
    for (const auto& v : o.vertices) {
      verts.insert(verts.end(), {v.x, v.y, v.z});
      top = std::max(top, v.y);
    }
    for (size_t i = 0; i + 2 < o.indices.size(); i += 3)
      tris.insert(tris.end(), {base + static_cast<int>(o.indices[i]), base + static_cast<int>(o.indices[i + 1]),
                               base + static_cast<int>(o.indices[i + 2])});
  }
  const int nv = static_cast<int>(verts.size() / 3), nt = static_cast<int>(tris.size() / 3);

  rcConfig cfg{};
  cfg.cs = cs;
  cfg.ch = p.cellHeight;
  cfg.walkableSlopeAngle = 45.0f;
  cfg.walkableHeight = static_cast<int>(std::ceil(p.agentHeight / cfg.ch));
  cfg.walkableClimb = static_cast<int>(std::floor(p.maxClimb / cfg.ch));
  // One cell more than the radius: contour simplification and rasterising may each move an edge by
  // up to a cell, and the path must keep the whole radius clear.
  cfg.walkableRadius = static_cast<int>(std::ceil(p.agentRadius / cs)) + 1;
  cfg.maxEdgeLen = static_cast<int>(12.0f / cs);
  cfg.maxSimplificationError = 0.5f;
  cfg.minRegionArea = 4;
  cfg.mergeRegionArea = 400;
  cfg.maxVertsPerPoly = 6;
  cfg.detailSampleDist = 6.0f * cs;
  cfg.detailSampleMaxError = cfg.ch;
  cfg.bmin[0] = lo.x;
  cfg.bmin[1] = -1.0f;
  cfg.bmin[2] = lo.y;
  cfg.bmax[0] = hi.x;
  cfg.bmax[1] = top + 1.0f;
  cfg.bmax[2] = hi.y;
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);

  rcContext ctx(false);
  RecastScratch s;
  s.hf = rcAllocHeightfield();
  if (!s.hf || !rcCreateHeightfield(&ctx, *s.hf, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch))
    throw Error("global planner: Recast could not create the heightfield (" + std::to_string(cfg.width) + " x " +
                std::to_string(cfg.height) + " cells)");
  std::vector<unsigned char> areas(static_cast<size_t>(nt), 0);
  rcMarkWalkableTriangles(&ctx, cfg.walkableSlopeAngle, verts.data(), nv, tris.data(), nt, areas.data());
  if (!rcRasterizeTriangles(&ctx, verts.data(), nv, tris.data(), areas.data(), nt, *s.hf, cfg.walkableClimb))
    throw Error("global planner: Recast could not rasterise the " + std::to_string(nt) + " triangles");
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *s.hf);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *s.hf);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *s.hf);
  s.chf = rcAllocCompactHeightfield();
  if (!s.chf || !rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *s.hf, *s.chf))
    throw Error("global planner: Recast could not build the compact heightfield");
  // Recast voxelises surfaces, so the floor inside a closed obstacle (a box taller than the agent)
  // would stay walkable: clear each obstacle's footprint (its convex hull) over its height.
  for (const auto& o : obstacles) {
    const std::vector<glm::vec2> hull = footprintHull(o.vertices);
    if (hull.size() < 3) continue;
    std::vector<float> hv;
    float ylo = 1e30f, yhi = -1e30f;
    for (const auto& v : o.vertices) {
      ylo = std::min(ylo, v.y);
      yhi = std::max(yhi, v.y);
    }
    for (const auto& h : hull) hv.insert(hv.end(), {h.x, 0.0f, h.y});
    rcMarkConvexPolyArea(&ctx, hv.data(), static_cast<int>(hull.size()), ylo - 2.0f * cfg.ch, yhi + cfg.ch, RC_NULL_AREA, *s.chf);
  }
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *s.chf))
    throw Error("global planner: Recast could not erode the floor by the agent radius");
  if (!rcBuildDistanceField(&ctx, *s.chf) ||
      !rcBuildRegions(&ctx, *s.chf, 0, cfg.minRegionArea, cfg.mergeRegionArea))
    throw Error("global planner: Recast could not build the regions");
  s.cset = rcAllocContourSet();
  if (!s.cset || !rcBuildContours(&ctx, *s.chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *s.cset))
    throw Error("global planner: Recast could not build the contours");
  s.pmesh = rcAllocPolyMesh();
  if (!s.pmesh || !rcBuildPolyMesh(&ctx, *s.cset, cfg.maxVertsPerPoly, *s.pmesh))
    throw Error("global planner: Recast could not build the polygon mesh");
  s.dmesh = rcAllocPolyMeshDetail();
  if (!s.dmesh || !rcBuildPolyMeshDetail(&ctx, *s.pmesh, *s.chf, cfg.detailSampleDist, cfg.detailSampleMaxError, *s.dmesh))
    throw Error("global planner: Recast could not build the detail mesh");
  if (s.pmesh->npolys == 0) throw Error("global planner: no walkable floor is left after eroding by the agent radius");
  if (s.pmesh->nverts >= 0xffff)
    throw Error("global planner: the mesh has " + std::to_string(s.pmesh->nverts) + " vertices, more than one tile holds");
  // Only the floor (y = 0) is walked on: the tops of walls and furniture are walkable surfaces to
  // Recast but not reachable, so they get no flag and no query ever lands on them.
  const int nvp = s.pmesh->nvp;
  int floorPolys = 0;
  for (int i = 0; i < s.pmesh->npolys; ++i) {
    float ymax = -1e30f;
    const unsigned short* poly = &s.pmesh->polys[static_cast<size_t>(i) * 2 * nvp];
    for (int j = 0; j < nvp && poly[j] != RC_MESH_NULL_IDX; ++j)
      ymax = std::max(ymax, s.pmesh->bmin[1] + s.pmesh->verts[3 * poly[j] + 1] * s.pmesh->ch);
    const bool floor = s.pmesh->areas[i] == RC_WALKABLE_AREA && ymax <= kFloorTolerance;
    s.pmesh->flags[i] = floor ? kWalkFlag : 0;
    floorPolys += floor ? 1 : 0;
  }
  if (floorPolys == 0) throw Error("global planner: no walkable floor is left after eroding by the agent radius");

  dtNavMeshCreateParams np{};
  np.verts = s.pmesh->verts;
  np.vertCount = s.pmesh->nverts;
  np.polys = s.pmesh->polys;
  np.polyAreas = s.pmesh->areas;
  np.polyFlags = s.pmesh->flags;
  np.polyCount = s.pmesh->npolys;
  np.nvp = s.pmesh->nvp;
  np.detailMeshes = s.dmesh->meshes;
  np.detailVerts = s.dmesh->verts;
  np.detailVertsCount = s.dmesh->nverts;
  np.detailTris = s.dmesh->tris;
  np.detailTriCount = s.dmesh->ntris;
  np.walkableHeight = p.agentHeight;
  np.walkableRadius = p.agentRadius;
  np.walkableClimb = p.maxClimb;
  rcVcopy(np.bmin, s.pmesh->bmin);
  rcVcopy(np.bmax, s.pmesh->bmax);
  np.cs = cfg.cs;
  np.ch = cfg.ch;
  np.buildBvTree = true;
  unsigned char* data = nullptr;
  int size = 0;
  if (!dtCreateNavMeshData(&np, &data, &size)) throw Error("global planner: Detour could not create the navigation mesh data");

  GlobalPlanner g;
  g.p_ = p;
  g.mesh_.reset(dtAllocNavMesh());
  if (!g.mesh_ || dtStatusFailed(g.mesh_->init(data, size, DT_TILE_FREE_DATA))) {
    dtFree(data);  // a failed init does not take the data
    throw Error("global planner: Detour could not initialise the navigation mesh");
  }
  g.query_.reset(dtAllocNavMeshQuery());
  if (!g.query_ || dtStatusFailed(g.query_->init(g.mesh_.get(), 4096)))
    throw Error("global planner: Detour could not initialise the query");
  g.polys_ = floorPolys;
  g.seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

bool GlobalPlanner::walkable(glm::vec2 q) const {
  if (!std::isfinite(q.x) || !std::isfinite(q.y)) return false;
  dtQueryFilter filter;
  filter.setIncludeFlags(kWalkFlag);
  const float c[3] = {q.x, 0.0f, q.y}, ext[3] = {0.05f, 0.25f, 0.05f};
  dtPolyRef ref = 0;
  float nearest[3];
  if (dtStatusFailed(query_->findNearestPoly(c, ext, &filter, &ref, nearest)) || ref == 0) return false;
  return std::hypot(nearest[0] - q.x, nearest[2] - q.y) < 1e-3f;
}

PlannedPath GlobalPlanner::findPath(glm::vec2 from, glm::vec2 to, float snap) const {
  if (!std::isfinite(from.x) || !std::isfinite(from.y) || !std::isfinite(to.x) || !std::isfinite(to.y))
    throw Error("global planner: findPath from " + pt(from) + " to " + pt(to) + ": a point is not finite");
  if (!std::isfinite(snap) || snap < 0) snap = 0.5f;
  snap = std::max(snap, 0.01f);
  PlannedPath r;
  dtQueryFilter filter;
  filter.setIncludeFlags(kWalkFlag);
  const float ext[3] = {snap, 0.25f, snap};
  const float a[3] = {from.x, 0.0f, from.y}, b[3] = {to.x, 0.0f, to.y};
  dtPolyRef sa = 0, sb = 0;
  float pa[3], pb[3];
  query_->findNearestPoly(a, ext, &filter, &sa, pa);
  query_->findNearestPoly(b, ext, &filter, &sb, pb);
  auto offMesh = [&](const char* which, glm::vec2 q) {
    char m[32];
    std::snprintf(m, sizeof m, "%.2f", snap);
    return std::string(which) + " " + pt(q) + " has no walkable floor within " + m +
           " m: it is inside an obstacle, closer than the agent radius to one, or off the floor";
  };
  // The query box may return a polygon whose nearest point is farther than `snap`.
  if (sa && std::hypot(pa[0] - from.x, pa[2] - from.y) > snap) sa = 0;
  if (sb && std::hypot(pb[0] - to.x, pb[2] - to.y) > snap) sb = 0;
  if (!sa) {
    r.reason = offMesh("start", from);
    return r;
  }
  if (!sb) {
    r.reason = offMesh("goal", to);
    return r;
  }
  std::vector<dtPolyRef> polys(kMaxPolys);
  int n = 0;
  const dtStatus st = query_->findPath(sa, sb, pa, pb, &filter, polys.data(), &n, kMaxPolys);
  if (dtStatusFailed(st) || n == 0) {
    r.reason = "Detour found no corridor from " + pt(from) + " to " + pt(to);
    return r;
  }
  float end[3] = {pb[0], pb[1], pb[2]};
  r.reached = polys[n - 1] == sb;
  if (!r.reached) query_->closestPointOnPoly(polys[n - 1], pb, end, nullptr);
  std::vector<float> straight(3 * kMaxPolys);
  int ns = 0;
  if (dtStatusFailed(query_->findStraightPath(pa, end, polys.data(), n, straight.data(), nullptr, nullptr, &ns, kMaxPolys)) ||
      ns == 0) {
    r.reached = false;
    r.reason = "Detour could not straighten the corridor from " + pt(from) + " to " + pt(to);
    return r;
  }
  for (int i = 0; i < ns; ++i) {
    const glm::vec2 q(straight[static_cast<size_t>(3 * i)], straight[static_cast<size_t>(3 * i + 2)]);
    if (!r.waypoints.empty()) r.length += glm::length(q - r.waypoints.back());
    r.waypoints.push_back(q);
  }
  if (!r.reached)
    r.reason = "goal " + pt(to) + " cannot be reached from " + pt(from) + ": no connected walkable floor; the path ends at " +
               pt(r.waypoints.back()) + ", the nearest reachable point";
  return r;
}

}  // namespace gp
