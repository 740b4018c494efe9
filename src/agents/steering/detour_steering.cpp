#include "agents/steering/detour_steering.h"

#include <recastnavigation/DetourCommon.h>
#include <recastnavigation/DetourCrowd.h>
#include <recastnavigation/DetourNavMesh.h>
#include <recastnavigation/DetourNavMeshBuilder.h>
#include <recastnavigation/DetourNavMeshQuery.h>
#include <recastnavigation/Recast.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "agents/scene/actor.h"
#include "comms/error.h"
#include "world/world.h"

namespace gp {

// The deleters are Nav's own: in an anonymous namespace they made Nav's members a type of internal
// linkage, which GCC warns of when the source is compiled inside a unity batch.
struct DetourSteering::Nav {
  struct CrowdDeleter {
    void operator()(dtCrowd* c) const { dtFreeCrowd(c); }
  };
  struct MeshDeleter {
    void operator()(dtNavMesh* m) const { dtFreeNavMesh(m); }
  };
  struct QueryDeleter {
    void operator()(dtNavMeshQuery* q) const { dtFreeNavMeshQuery(q); }
  };
  std::unique_ptr<dtNavMesh, MeshDeleter> mesh;
  std::unique_ptr<dtNavMeshQuery, QueryDeleter> query;
  std::unique_ptr<dtCrowd, CrowdDeleter> crowd;
  dtQueryFilter filter;
  std::vector<int> agent;  // crowd index per actor, -1 when not in the crowd
  float ext[3] = {2, 2, 2};
};

DetourSteering::DetourSteering(World& world, std::vector<DetourActorSpec> actors, const DetourSteeringParams& p)
    : Agent("detour_steering"), world_(world), specs_(std::move(actors)), p_(p) {
  for (size_t i = 0; i < specs_.size(); ++i) {
    const DetourActorSpec& s = specs_[i];
    const std::string where = "detour steering: actor " + std::to_string(i);
    if (!s.actor) throw Error(where + ": no actor");
    if (!(s.radius > 0) || !(s.maxSpeed > 0)) throw Error(where + " (" + s.actor->id() + "): radius and speed must be positive");
    for (const glm::vec2& g : s.goals)
      if (!std::isfinite(g.x) || !std::isfinite(g.y)) throw Error(where + " (" + s.actor->id() + "): a goal is not finite");
    const CommBundle* walk = s.actor->bundle().findChild("walk");
    CommBase* r = walk ? walk->find("request") : nullptr;
    if (!r || r->type() != typeid(WalkRequest))
      throw Error(where + " (" + s.actor->id() + "): no walk.request (the actor has no navigation agent)");
    requests_.push_back(static_cast<Comm<WalkRequest>*>(r));
  }
  reset();
}

DetourSteering::~DetourSteering() = default;

void DetourSteering::reset() {
  const size_t n = specs_.size();
  goal_.assign(n, 0);
  stopped_.assign(n, 0);
  lastSent_.assign(n, -1);
  lastDir_.assign(n, glm::vec2(0.0f));
  needRebuild_ = 1;
}

void DetourSteering::build() {
  // The floor: everything the actors may need to reach, plus a margin.
  glm::vec2 lo(1e30f), hi(-1e30f);
  float maxRadius = 0.1f;
  for (const DetourActorSpec& s : specs_) {
    const glm::vec3 p = *s.actor->body().position.ptr();
    lo = glm::min(lo, glm::vec2(p.x, p.z));
    hi = glm::max(hi, glm::vec2(p.x, p.z));
    for (const glm::vec2& g : s.goals) {
      lo = glm::min(lo, g);
      hi = glm::max(hi, g);
    }
    maxRadius = std::max(maxRadius, s.radius);
  }
  struct Tri {
    std::vector<float> v;
    std::vector<int> t;
  } obstacles;
  for (const PhysicalObject* o : world_.avoid()) {
    if (*o->person.ptr() || *o->moving.ptr() || !o->mesh()) continue;
    const glm::mat4 m = o->transform();
    const int base = static_cast<int>(obstacles.v.size() / 3);
    for (const glm::vec3& q : o->mesh()->positions) {
      const glm::vec3 w = glm::vec3(m * glm::vec4(q, 1.0f));
      obstacles.v.insert(obstacles.v.end(), {w.x, w.y, w.z});
      lo = glm::min(lo, glm::vec2(w.x, w.z));
      hi = glm::max(hi, glm::vec2(w.x, w.z));
    }
    for (uint32_t idx : o->mesh()->indices) obstacles.t.push_back(base + static_cast<int>(idx));
  }
  if (specs_.empty()) lo = hi = glm::vec2(0.0f);
  lo -= glm::vec2(p_.margin);
  hi += glm::vec2(p_.margin);

  rcConfig cfg{};
  cfg.cs = p_.cellSize > 0 ? p_.cellSize : maxRadius / 5.0f;
  cfg.ch = 0.1f;
  cfg.walkableSlopeAngle = 45.0f;
  cfg.walkableHeight = static_cast<int>(std::ceil(p_.agentHeight / cfg.ch));
  cfg.walkableClimb = 2;  // 0.2 m: nothing SteerSuite has is climbed
  cfg.walkableRadius = static_cast<int>(std::ceil(maxRadius / cfg.cs));
  cfg.maxEdgeLen = static_cast<int>(4.0f / cfg.cs);
  cfg.maxSimplificationError = 1.3f;
  cfg.minRegionArea = 8 * 8;
  cfg.mergeRegionArea = 20 * 20;
  cfg.maxVertsPerPoly = 6;
  cfg.detailSampleDist = cfg.cs * 6;
  cfg.detailSampleMaxError = cfg.ch;
  const float bmin[3] = {lo.x, -1.0f, lo.y}, bmax[3] = {hi.x, 4.0f, hi.y};
  rcVcopy(cfg.bmin, bmin);
  rcVcopy(cfg.bmax, bmax);
  rcCalcGridSize(cfg.bmin, cfg.bmax, cfg.cs, &cfg.width, &cfg.height);
  if (static_cast<double>(cfg.width) * cfg.height > 4.0e7)
    throw Error("detour steering: the floor (" + std::to_string(cfg.width) + " x " + std::to_string(cfg.height) +
                " cells) is too large");

  rcContext ctx(false);
  auto fail = [](const char* stage) { throw Error(std::string("detour steering: Recast failed to ") + stage); };
  rcHeightfield* hf = rcAllocHeightfield();
  rcCompactHeightfield* chf = rcAllocCompactHeightfield();
  rcContourSet* cset = rcAllocContourSet();
  rcPolyMesh* pm = rcAllocPolyMesh();
  rcPolyMeshDetail* dm = rcAllocPolyMeshDetail();
  struct Free {
    rcHeightfield*& hf;
    rcCompactHeightfield*& chf;
    rcContourSet*& cset;
    rcPolyMesh*& pm;
    rcPolyMeshDetail*& dm;
    ~Free() {
      rcFreeHeightField(hf);
      rcFreeCompactHeightfield(chf);
      rcFreeContourSet(cset);
      rcFreePolyMesh(pm);
      rcFreePolyMeshDetail(dm);
    }
  } freeAll{hf, chf, cset, pm, dm};
  if (!rcCreateHeightfield(&ctx, *hf, cfg.width, cfg.height, cfg.bmin, cfg.bmax, cfg.cs, cfg.ch)) fail("make the heightfield");
  // The floor first, walkable; then the obstacles, never walkable: a span merged with a taller
  // obstacle span keeps the obstacle's (null) area, so no floor survives under an obstacle.
  const float floorV[12] = {lo.x, 0, lo.y, hi.x, 0, lo.y, hi.x, 0, hi.y, lo.x, 0, hi.y};
  const int floorT[6] = {0, 2, 1, 0, 3, 2};
  const unsigned char floorA[2] = {RC_WALKABLE_AREA, RC_WALKABLE_AREA};
  if (!rcRasterizeTriangles(&ctx, floorV, 4, floorT, floorA, 2, *hf, cfg.walkableClimb)) fail("rasterise the floor");
  if (!obstacles.t.empty()) {
    std::vector<unsigned char> areas(obstacles.t.size() / 3, RC_NULL_AREA);
    if (!rcRasterizeTriangles(&ctx, obstacles.v.data(), static_cast<int>(obstacles.v.size() / 3), obstacles.t.data(), areas.data(),
                              static_cast<int>(areas.size()), *hf, cfg.walkableClimb))
      fail("rasterise the obstacles");
  }
  rcFilterLowHangingWalkableObstacles(&ctx, cfg.walkableClimb, *hf);
  rcFilterLedgeSpans(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf);
  rcFilterWalkableLowHeightSpans(&ctx, cfg.walkableHeight, *hf);
  if (!rcBuildCompactHeightfield(&ctx, cfg.walkableHeight, cfg.walkableClimb, *hf, *chf)) fail("compact the heightfield");
  if (!rcErodeWalkableArea(&ctx, cfg.walkableRadius, *chf)) fail("erode the floor");
  // Watershed regions: monotone ones give polygons tens of metres long, whose edge midpoints
  // mislead Detour's A* into long ways round (curves.xml went round a 100 m wall).
  if (!rcBuildDistanceField(&ctx, *chf)) fail("build the distance field");
  if (!rcBuildRegions(&ctx, *chf, 0, cfg.minRegionArea, cfg.mergeRegionArea)) fail("build regions");
  if (!rcBuildContours(&ctx, *chf, cfg.maxSimplificationError, cfg.maxEdgeLen, *cset)) fail("build contours");
  if (!rcBuildPolyMesh(&ctx, *cset, cfg.maxVertsPerPoly, *pm)) fail("build the polygon mesh");
  if (!rcBuildPolyMeshDetail(&ctx, *pm, *chf, cfg.detailSampleDist, cfg.detailSampleMaxError, *dm)) fail("build the detail mesh");
  if (pm->nverts >= 0xffff) throw Error("detour steering: the navigation mesh has too many vertices for one tile");
  for (int i = 0; i < pm->npolys; ++i) pm->flags[i] = pm->areas[i] == RC_WALKABLE_AREA ? 1 : 0;

  dtNavMeshCreateParams np{};
  np.verts = pm->verts;
  np.vertCount = pm->nverts;
  np.polys = pm->polys;
  np.polyAreas = pm->areas;
  np.polyFlags = pm->flags;
  np.polyCount = pm->npolys;
  np.nvp = pm->nvp;
  np.detailMeshes = dm->meshes;
  np.detailVerts = dm->verts;
  np.detailVertsCount = dm->nverts;
  np.detailTris = dm->tris;
  np.detailTriCount = dm->ntris;
  np.walkableHeight = p_.agentHeight;
  np.walkableRadius = maxRadius;
  np.walkableClimb = cfg.walkableClimb * cfg.ch;
  rcVcopy(np.bmin, pm->bmin);
  rcVcopy(np.bmax, pm->bmax);
  np.cs = cfg.cs;
  np.ch = cfg.ch;
  np.buildBvTree = true;
  unsigned char* data = nullptr;
  int size = 0;
  if (!dtCreateNavMeshData(&np, &data, &size)) throw Error("detour steering: Detour refused the navigation mesh data");
  auto nav = std::make_unique<Nav>();
  nav->mesh.reset(dtAllocNavMesh());
  if (dtStatusFailed(nav->mesh->init(data, size, DT_TILE_FREE_DATA))) {
    dtFree(data);
    throw Error("detour steering: Detour could not initialise the navigation mesh");
  }
  nav->query.reset(dtAllocNavMeshQuery());
  if (dtStatusFailed(nav->query->init(nav->mesh.get(), 2048))) throw Error("detour steering: navigation query init failed");
  nav->filter.setIncludeFlags(1);
  nav->filter.setExcludeFlags(0);
  nav->ext[0] = nav->ext[2] = 2.0f * maxRadius + 1.0f;
  nav->ext[1] = 2.0f;
  polys_ = pm->npolys;
  nav_ = std::move(nav);
}

void DetourSteering::rebuildCrowd() {
  Nav& n = *nav_;
  float maxRadius = 0.1f;
  for (const DetourActorSpec& s : specs_) maxRadius = std::max(maxRadius, s.radius);
  n.crowd.reset(dtAllocCrowd());
  if (!n.crowd->init(std::max<int>(1, static_cast<int>(specs_.size())), maxRadius, n.mesh.get()))
    throw Error("detour steering: DetourCrowd could not be initialised");
  // The avoidance quality RecastDemo calls "high" (adaptive sampling, 7 divisions, 3 rings).
  dtObstacleAvoidanceParams ap = *n.crowd->getObstacleAvoidanceParams(0);
  ap.velBias = 0.5f;
  ap.adaptiveDivs = 7;
  ap.adaptiveRings = 3;
  ap.adaptiveDepth = 3;
  n.crowd->setObstacleAvoidanceParams(0, &ap);
  n.agent.assign(specs_.size(), -1);
  for (size_t i = 0; i < specs_.size(); ++i) {
    if (finished(i)) continue;
    const DetourActorSpec& s = specs_[i];
    dtCrowdAgentParams cp{};
    cp.radius = s.radius;
    cp.height = p_.agentHeight;
    cp.maxAcceleration = p_.maxAcceleration;
    cp.maxSpeed = s.maxSpeed;
    cp.collisionQueryRange = s.radius * 12.0f;
    cp.pathOptimizationRange = s.radius * 30.0f;
    cp.updateFlags = DT_CROWD_ANTICIPATE_TURNS | DT_CROWD_OPTIMIZE_VIS | DT_CROWD_OPTIMIZE_TOPO | DT_CROWD_OBSTACLE_AVOIDANCE |
                     DT_CROWD_SEPARATION;
    cp.obstacleAvoidanceType = 0;
    cp.separationWeight = 2.0f;
    const glm::vec3 b = *s.actor->body().position.ptr();
    const float pos[3] = {b.x, 0.0f, b.z};
    const int idx = n.crowd->addAgent(pos, &cp);
    if (idx < 0) continue;  // off the mesh entirely: left standing (counted as not reached)
    n.agent[i] = idx;
    const glm::vec2 g = s.goals[static_cast<size_t>(goal_[i])];
    const float gp[3] = {g.x, 0.0f, g.y};
    dtPolyRef ref = 0;
    float near[3];
    n.query->findNearestPoly(gp, n.ext, &n.filter, &ref, near);
    if (ref) n.crowd->requestMoveTarget(idx, ref, near);
  }
  needRebuild_ = 0;
}

void DetourSteering::send(size_t i, glm::vec2 target, const FrameContext& ctx) {
  WalkRequest r;
  r.position = glm::vec3(target.x, 0.0f, target.y);
  r.requester = static_cast<int32_t>(i);
  requests_[i]->set(r);
  lastSent_[i] = ctx.frame;
}

void DetourSteering::advanceFrame(const FrameContext& ctx) {
  if (!nav_) build();
  if (needRebuild_) rebuildCrowd();
  Nav& n = *nav_;
  dtCrowd& crowd = *n.crowd;
  const float dt = static_cast<float>(ctx.dt);
  for (size_t i = 0; i < specs_.size(); ++i) {
    if (finished(i)) continue;
    const DetourActorSpec& s = specs_[i];
    const glm::vec3 b = *s.actor->body().position.ptr();
    const glm::vec2 p(b.x, b.z);
    bool retarget = false;
    while (!finished(i) && glm::length(s.goals[static_cast<size_t>(goal_[i])] - p) <= s.radius) {
      ++goal_[i];
      retarget = true;
    }
    const int idx = n.agent[i];
    if (finished(i)) {
      if (idx >= 0) crowd.removeAgent(idx);
      n.agent[i] = -1;
      send(i, s.goals.back(), ctx);
      stopped_[i] = 1;
      continue;
    }
    if (idx < 0) continue;
    dtCrowdAgent* ag = crowd.getEditableAgent(idx);
    if (!ag || !ag->active) continue;
    // The walk generator, not the crowd, moved the body: put the crowd agent where it is.
    const float pos[3] = {p.x, 0.0f, p.y};
    if (ag->state == DT_CROWDAGENT_STATE_WALKING) {
      ag->corridor.movePosition(pos, n.query.get(), &n.filter);
      dtVcopy(ag->npos, ag->corridor.getPos());
    }
    // The crowd keeps its own velocity (what it decided last frame): the body follows it with the
    // walk's lag, and feeding that lag back makes neighbours keep swerving the same way.
    if (retarget) {
      const glm::vec2 g = s.goals[static_cast<size_t>(goal_[i])];
      const float gp[3] = {g.x, 0.0f, g.y};
      dtPolyRef ref = 0;
      float near[3];
      n.query->findNearestPoly(gp, n.ext, &n.filter, &ref, near);
      if (ref) crowd.requestMoveTarget(idx, ref, near);
    }
  }
  crowd.update(dt, nullptr);
  const float cosTurn = std::cos(glm::radians(p_.resendAngleDeg));
  for (size_t i = 0; i < specs_.size(); ++i) {
    const int idx = n.agent[i];
    if (finished(i) || idx < 0) continue;
    const dtCrowdAgent* ag = crowd.getAgent(idx);
    if (!ag || !ag->active) continue;
    const DetourActorSpec& s = specs_[i];
    const glm::vec3 b = *s.actor->body().position.ptr();
    const glm::vec2 p(b.x, b.z);
    const glm::vec2 v(ag->vel[0], ag->vel[2]);
    const float speed = glm::length(v);
    if (!std::isfinite(speed)) continue;
    if (speed < p_.stopSpeed) {
      if (!stopped_[i]) {
        send(i, p, ctx);
        stopped_[i] = 1;
      }
      continue;
    }
    const glm::vec2 dir = v / speed;
    const bool turned = glm::dot(dir, lastDir_[i]) < cosTurn;
    if (!stopped_[i] && !turned && lastSent_[i] >= 0 && ctx.frame - lastSent_[i] < p_.resendFrames) continue;
    const bool last = goal_[i] + 1 == static_cast<int>(s.goals.size());
    const glm::vec2 g = s.goals[static_cast<size_t>(goal_[i])];
    float reach = std::max(p_.minTarget, speed * p_.horizon);
    glm::vec2 target;
    if (last && glm::length(g - p) <= reach) {
      target = g;
    } else {
      // Cut short where the mesh ends in that direction (a wall), but not below a step or two.
      const float from[3] = {ag->npos[0], ag->npos[1], ag->npos[2]};
      const float to[3] = {ag->npos[0] + dir.x * reach, ag->npos[1], ag->npos[2] + dir.y * reach};
      float t = 1.0f, hitNormal[3];
      dtPolyRef path[16];
      int npath = 0;
      const dtPolyRef start = ag->corridor.getFirstPoly();
      if (start && dtStatusSucceed(n.query->raycast(start, from, to, &n.filter, &t, hitNormal, path, &npath, 16)) && t < 1.0f)
        reach = std::max(p_.minTarget * 0.5f, reach * t);
      target = p + dir * reach;
    }
    send(i, target, ctx);
    lastDir_[i] = dir;
    stopped_[i] = 0;
  }
}

void DetourSteering::saveState(StateWriter& w) const {
  const uint64_t n = specs_.size();
  w.pod(n);
  w.raw(goal_.data(), n * sizeof(int32_t));
  w.raw(stopped_.data(), n * sizeof(int32_t));
  w.raw(lastSent_.data(), n * sizeof(int32_t));
  w.raw(lastDir_.data(), n * sizeof(glm::vec2));
  w.pod(needRebuild_);
}

void DetourSteering::loadState(StateReader& r) {
  const auto n = r.pod<uint64_t>();
  if (n != specs_.size()) throw std::logic_error("DetourSteering: state for another crowd");
  r.raw(goal_.data(), n * sizeof(int32_t));
  r.raw(stopped_.data(), n * sizeof(int32_t));
  r.raw(lastSent_.data(), n * sizeof(int32_t));
  r.raw(lastDir_.data(), n * sizeof(glm::vec2));
  r.pod<int32_t>();
  needRebuild_ = 1;  // the crowd's internal state is not in the snapshot: rebuild from the bodies
}

}  // namespace gp
