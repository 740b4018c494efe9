#pragma once
// World: the physical objects of a scene, lists of them per flag, and a spatial index (thesis A.2).
// The lists let tests skip whole classes of objects (only occluders in the occlusion test, only
// moving objects for the side-on collision agents); the grid answers neighbourhood queries.
//
// Its agents (added by addAgents) run first in every frame:
//   WorldUpdate  (Phase::World)  files moved objects in the grid, sets the velocity of objects that
//                                follow their keys from the keys' rate of change
//   BallisticMotion (Phase::World)  flies launched objects (projectile motion, optional drag)
//   VelocityRecord (Phase::Record)  velocity of objects agents moved this frame, by difference
// The per-frame work touches only the objects that can move: a position or orientation with two or
// more keys, one held or left by an agent, or a launch. An object that stands on one key keeps its
// grid entry and its zero velocity without being visited (the whole world is swept at frame 0 and
// after a frame is restored), so 10,000 props cost no more per frame than 100.
#include <cassert>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "agents/timeline.h"
#include "world/physical_object.h"
#include "world/spatial_grid.h"

namespace gp {

// Projectile launch (3.5.2). Angles in degrees: azimuth about +y from +z towards +x, elevation up
// from the horizontal. drag rho >= 0 gives a = -rho |V| V (1/m).
struct Launch {
  double launchTime = 0;  // s
  glm::vec3 from{0};      // m, the object's position (bottom centre) at launch
  double speed = 0;       // m/s
  double elevation = 0;   // deg
  double azimuth = 0;     // deg
  double drag = 0;        // 1/m
  glm::vec3 initialVelocity() const;
};
constexpr float kGravity = 9.81f;  // m/s^2

class World {
 public:
  explicit World(Timeline& t, float gridCell = 2.0f);
  ~World();

  Timeline& timeline() const { return timeline_; }
  // Adds an object (a structural change). Ids are unique and contain no '.'.
  PhysicalObject& addObject(const std::string& id, MeshPtr mesh, const ObjectFlags& flags, glm::vec3 colour = glm::vec3(0.7f));
  // Makes an object fly from its launch (must be called before the world's agents are added).
  void addBallistic(PhysicalObject& o, const Launch& launch);
  // Adds the world's agents to the timeline; call once, after the objects.
  void addAgents();

  PhysicalObject* find(std::string_view id) const;
  PhysicalObject& object(uint32_t index) const { return *objects_[index]; }
  size_t size() const { return objects_.size(); }
  const std::vector<PhysicalObject*>& all() const { return all_; }
  const std::vector<PhysicalObject*>& people() const { return people_; }
  const std::vector<PhysicalObject*>& moving() const { return moving_; }
  const std::vector<PhysicalObject*>& avoid() const { return avoid_; }
  const std::vector<PhysicalObject*>& occluding() const { return occluding_; }

  // An object's bounding-box centre as perception sees it in the frame being computed: the value at
  // the end of the World phase, after the world's own agents have moved their objects, which stays
  // exact through the Perception and Attention phases, since nothing moves an object before the
  // Behaviour phase (the sanitizer build checks it). Computed on the first read and kept in one
  // dense array: in a crowd, where every actor's peripheral vision reads the same few hundred
  // objects, reading three comms per object per reader was most of perception's time. A value is
  // kept across frames until its object is mobile (mobile()) in a frame, or the whole world is swept:
  // the trees of a forest are computed once, not once a frame (their four comms were a cache miss
  // each, every frame, for every tree some actor saw).
  glm::vec3 perceivedCentre(uint32_t index) const {
    if (perceivedStamp_[index] != perceivedEpoch_) {
      perceived_[index] = objects_[index]->centre();
      perceivedStamp_[index] = perceivedEpoch_;
    }
#ifdef GEPPETTO_EXPENSIVE_CHECKS
    assert(perceived_[index] == objects_[index]->centre() && "perceivedCentre read outside Perception/Attention");
#endif
    return perceived_[index];
  }

  // Neighbourhood queries (ground plane) at the current frame's positions.
  const SpatialGrid& grid() const { return grid_; }
  void refreshIndex();  // files every object whose position changed (called by WorldUpdate)
  // The objects that may move in the frame being computed (ascending indices): see the top.
  const std::vector<uint32_t>& mobile() const { return mobile_; }
  template <class Fn>
  void within(const glm::vec3& p, float r, Fn&& fn) const {
    grid_.within(glm::vec2(p.x, p.z), r, [&](uint32_t i) { fn(*objects_[i]); });
  }
  template <class Fn>
  void inCone(const glm::vec3& apex, const glm::vec3& dir, float halfAngleDeg, float r, Fn&& fn) const {
    inConeIndices(apex, dir, halfAngleDeg, r, [&](uint32_t i) { fn(*objects_[i]); });
  }
  // inCone reporting each object's index only: a caller that needs no more than the index and
  // perceivedCentre does not touch the objects (a cache miss each, for every object in view).
  template <class Fn>
  void inConeIndices(const glm::vec3& apex, const glm::vec3& dir, float halfAngleDeg, float r, Fn&& fn) const {
    glm::vec2 d(dir.x, dir.z);
    const float len = glm::length(d);
    d = len > 1e-6f ? d / len : glm::vec2(0, 1);
    grid_.inCone(glm::vec2(apex.x, apex.z), d, halfAngleDeg, r, fn);
  }
  // inCone restricted to a strip ahead of the apex (SpatialGrid::inStrip): for a query about the
  // actor's path, which visits the cells along it rather than all of the cone's.
  template <class Fn>
  void inStrip(const glm::vec3& apex, const glm::vec3& dir, float length, float halfWidth, float halfAngleDeg, float r,
               Fn&& fn) const {
    glm::vec2 d(dir.x, dir.z);
    const float len = glm::length(d);
    d = len > 1e-6f ? d / len : glm::vec2(0, 1);
    grid_.inStrip(glm::vec2(apex.x, apex.z), d, length, halfWidth, halfAngleDeg, r, [&](uint32_t i) { fn(*objects_[i]); });
  }

 private:
  friend class WorldUpdate;
  friend class VelocityRecord;
  friend class PerceivedCentres;
  Timeline& timeline_;
  CommBundle& bundle_;
  std::vector<std::unique_ptr<PhysicalObject>> objects_;
  std::unordered_map<std::string, uint32_t> byId_;
  std::vector<PhysicalObject*> all_, people_, moving_, avoid_, occluding_;
  std::vector<std::pair<PhysicalObject*, Launch>> launches_;
  SpatialGrid grid_;
  std::vector<glm::vec3> filed_;       // position each object was last filed at
  std::vector<glm::vec3> frameStart_;  // positions at the start of this frame (agent-driven objects)
  void refreshOne(uint32_t index);
  void collectMobile();
  std::vector<uint32_t> keyedMobile_;  // varying keys or launched; rebuilt when the shape epoch moves
  uint64_t shapeSeen_ = UINT64_MAX;
  std::vector<uint32_t> mobile_;
  std::vector<uint64_t> mobileStamp_;
  uint64_t mobileEpoch_ = 0;
  bool sweepAll_ = true;  // the next frame visits every object (after a restore)
  // perceivedCentre's values, and the sweep of the world (an epoch) each is valid in; a mobile
  // object's stamp is cleared every frame.
  mutable std::vector<glm::vec3> perceived_;
  mutable std::vector<uint64_t> perceivedStamp_;
  uint64_t perceivedEpoch_ = 1;
  bool perceivedSweep_ = true;  // the World phase of this frame swept every object
  bool agentsAdded_ = false;
};

}  // namespace gp
