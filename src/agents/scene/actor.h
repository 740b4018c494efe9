#pragma once
// Actor: one mannequin in the scene. Its body is a person object in the world (so other actors
// see, avoid and track it like any object), and its parameters are comms in "actors.<id>":
//   attention.<name>  the attention manager's parameters (src/world/scene_params.h, 4.4.5)
//   walking.<name>    the walking agents' parameters (chapter 6)
//   features.<name>   the actor's own reaction value for a feature (3.4.3)
//   state             what it is doing ("standing", "walking", ...; docs/dump-format.md)
// Body volume for bumps: a vertical cylinder of kBodyRadius around the pelvis, from the ground to
// kBodyHeight.
#include <map>
#include <string>

#include "world/physical_object.h"
#include "world/scene_file.h"

namespace gp {

constexpr float kBodyRadius = 0.2f;   // m
constexpr float kBodyHeight = 1.75f;  // m
constexpr float kPelvisHeight = 0.95f;  // m, the root above the ground when standing

class Actor {
 public:
  Actor(CommBundle& bundle, PhysicalObject& body, const ActorDesc& desc);

  const std::string& id() const { return body_.id(); }
  PhysicalObject& body() const { return body_; }
  CommBundle& bundle() const { return bundle_; }
  CommBundle& attention() const { return attention_; }
  CommBundle& walking() const { return walking_; }
  Comm<std::string>& state;

  // The actor's own value for a feature, or nullopt; substitute features it sees instead of an
  // object's own (3.4.3), or nullopt.
  std::optional<double> ownFeature(const std::string& name) const;
  std::optional<double> substituteFeature(const std::string& objectId, const std::string& name) const;

  // The value of an object's feature as this actor sees it: its substitute if it holds one, else
  // the object's own; nullopt when neither has the feature.
  std::optional<double> seenFeature(const PhysicalObject& o, const std::string& name) const;
  // Probability of reacting to an object (3.4.3): for each named feature that both the object (as
  // seen) and the actor have, the product of the two values; the mean of those products when
  // several apply; 0 when none applies.
  double reactionProbability(const PhysicalObject& o, const std::vector<std::string>& features) const;

  // Root (pelvis) position and heading at the current frame.
  glm::vec3 root() const;
  float yawDeg() const;  // about +y from +z towards +x

 private:
  CommBundle& bundle_;
  PhysicalObject& body_;
  CommBundle& attention_;
  CommBundle& walking_;
  std::map<std::string, std::map<std::string, double>> substitutes_;
  std::map<std::string, double> own_;
};

}  // namespace gp
