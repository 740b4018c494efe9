#pragma once
// PhysicalObject: anything in the world an actor can see, avoid or pick up, actors' bodies
// included (thesis A.2). Its basic properties are comms in the bundle "objects.<id>", so they can be
// keyed by the animator, driven by agents (ballistic flight, a hand carrying it) and addressed by
// path from scene files, --set and the GUI:
//   position      keyed vec3, m, world: the centre of the bottom of the bounding box
//   orientation   keyed quat, world
//   velocity      continuous vec3, m/s, derived from the keys' rate or from how agents move it
//   bbox_min/max  const vec3, m, object frame: the two extreme points of the mesh's bounding box
//   person, moving, avoid, occluding   const bool flags
//   features.<name>  keyed double in [0, 1] (3.4.3), e.g. features.interest
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <string>

#include "comms/comm_bundle.h"
#include "world/mesh.h"

namespace gp {

struct ObjectFlags {
  bool person = false;     // a person (an actor's body)
  bool moving = false;     // moving now or might move
  bool avoid = false;      // actors must not walk into it
  bool occluding = false;  // significantly occludes other objects (3.4.4)
};

class PhysicalObject {
 public:
  PhysicalObject(CommBundle& bundle, std::string id, uint32_t index, MeshPtr mesh, const ObjectFlags& flags,
                 glm::vec3 colour);

  const std::string& id() const { return id_; }
  uint32_t index() const { return index_; }  // dense index in the world
  CommBundle& bundle() const { return bundle_; }
  const MeshPtr& mesh() const { return mesh_; }
  glm::vec3 colour() const { return colour_; }

  Comm<glm::vec3>& position;
  Comm<glm::quat>& orientation;
  Comm<glm::vec3>& velocity;
  Comm<glm::vec3>& bboxMin;
  Comm<glm::vec3>& bboxMax;
  Comm<bool>& person;
  Comm<bool>& moving;
  Comm<bool>& avoid;
  Comm<bool>& occluding;

  // Features: a value in [0, 1]; nullopt when the object does not have the feature (not 0).
  std::optional<double> feature(std::string_view name) const;
  // Sets a feature's value (a key at `frame`), adding the feature if absent (a structural change).
  void setFeature(const std::string& name, double value, int frame = 0);
  CommBundle& features() const { return features_; }

  // Geometry at the current frame (world frame, metres).
  glm::vec3 centre() const;        // the bounding box's centre
  glm::vec3 halfExtents() const;   // half the bounding box's size, object frame
  float footprintRadius() const;   // radius of a circle around the footprint, on the ground
  glm::mat4 transform() const;     // object frame -> world
  // True when agents (not keys) write the velocity comm, e.g. a ballistic mover.
  bool velocityDriven = false;

 private:
  CommBundle& bundle_;
  std::string id_;
  uint32_t index_;
  MeshPtr mesh_;
  glm::vec3 colour_;
  CommBundle& features_;
};

}  // namespace gp
