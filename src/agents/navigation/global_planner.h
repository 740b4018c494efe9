#pragma once
// The global planner (beyond the thesis; issue 6): when the reactive walking agents cannot find a
// way through a dense static layout (the flat of Figures 6.26-6.27), it gives the actor
// intermediate destinations. A Recast navigation mesh is built once over the world's static
// geometry, the floor eroded by the actor's radius; Detour then finds the shortest corridor and its
// straightened path. The reactive hierarchy still handles moving and small obstacles along it.
//
// Only static obstacles go in: objects flagged avoid (or, with the option, occluding), not moving
// and not a person. Everything is deterministic: the same obstacles give the same mesh and paths.
// Not thread-safe: findPath uses the query's node pool.
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

class dtNavMesh;
class dtNavMeshQuery;

namespace gp {

class World;

// A static obstacle as world-space triangles (metres).
struct NavObstacle {
  std::string id;                  // for messages
  std::vector<glm::vec3> vertices;
  std::vector<uint32_t> indices;   // three per triangle
  // A box standing on the floor: bottom centre `base` (world), size (x width, y height, z depth),
  // turned `yawDeg` about +y.
  static NavObstacle box(const std::string& id, glm::vec3 base, glm::vec3 size, float yawDeg = 0.0f);
};

struct GlobalPlannerParams {
  float agentRadius = 0.3f;        // m, kept from every obstacle, 0.05..5, default 0.3 (the body's radius)
  float agentHeight = 1.8f;        // m, overhangs lower than this block, 0.5..5, default 1.8
  float maxClimb = 0.05f;          // m, ledges the path may step up, 0..1, default 0.05 (so low
                                   // objects are walked round; leave them out to step over them)
  float cellSize = 0.0f;           // m, floor resolution, 0 = agentRadius / 3; 0.01..1
  float cellHeight = 0.05f;        // m, vertical resolution, 0.01..0.5, default 0.05
  float margin = 5.0f;             // m, floor beyond the obstacles' bounds, 0..1000, default 5
  bool useBounds = false;          // when true the floor is exactly boundsMin..boundsMax (x, z)
  glm::vec2 boundsMin{-50.0f}, boundsMax{50.0f};
  float minObstacleHeight = 0.0f;  // m, fromWorld leaves out objects lower than this, 0..10, default 0
  bool includeOccluding = false;   // fromWorld also takes occluding objects that are not avoid
};

struct PlannedPath {
  bool reached = false;             // the path ends at the goal
  std::vector<glm::vec2> waypoints; // m, floor (x, z): the start, the corners, the end (or the
                                    // nearest reachable point when !reached)
  float length = 0.0f;              // m, along the waypoints
  std::string reason;               // when !reached: why, e.g. "goal (3, 4) is inside an obstacle"
};

class GlobalPlanner {
 public:
  // Builds the navigation mesh. Throws gp::Error naming the stage that failed (bad parameters,
  // a non-finite vertex, a floor too large, Recast or Detour refusing).
  static GlobalPlanner build(const std::vector<NavObstacle>& obstacles, const GlobalPlannerParams& p = {});
  // The world's static obstacles at the current frame (see the header comment).
  static GlobalPlanner fromWorld(const World& w, const GlobalPlannerParams& p = {});
  static std::vector<NavObstacle> staticObstacles(const World& w, const GlobalPlannerParams& p = {});

  GlobalPlanner(GlobalPlanner&&) noexcept;
  GlobalPlanner& operator=(GlobalPlanner&&) noexcept;
  ~GlobalPlanner();

  // The shortest path on the floor (m). Points off the mesh snap to the nearest walkable point
  // within `snap` metres; beyond that the path is not reached and the reason says which end.
  // Throws gp::Error on non-finite input.
  PlannedPath findPath(glm::vec2 from, glm::vec2 to, float snap = 0.5f) const;
  // Is p on the walkable floor (at least agentRadius from every obstacle)?
  bool walkable(glm::vec2 p) const;

  const GlobalPlannerParams& params() const { return p_; }
  int polygons() const { return polys_; }  // floor polygons in the mesh
  double buildSeconds() const { return seconds_; }  // wall time of build (for the record only)

 private:
  GlobalPlanner() = default;
  struct Deleter {
    void operator()(dtNavMesh* m) const;
    void operator()(dtNavMeshQuery* q) const;
  };
  GlobalPlannerParams p_;
  std::unique_ptr<dtNavMesh, Deleter> mesh_;
  std::unique_ptr<dtNavMeshQuery, Deleter> query_;
  int polys_ = 0;
  double seconds_ = 0.0;
};

}  // namespace gp
