#pragma once
// Choosing a camera by name, as `--camera NAME|follow:ACTOR|face:ACTOR` and the viewer's camera
// menu do: named cameras come from the scene; follow and face cameras are built from an actor's
// pose at the frame being drawn.
#include <string>
#include <vector>

#include "gui/render/camera.h"

namespace gp::render {

// Where an actor is at one frame, as the follow and face cameras need it.
struct ActorFrame {
  std::string name;
  glm::vec3 position{0.0f};                 // feet, metres
  glm::vec3 forward{0.0f, 0.0f, 1.0f};      // body facing (actor +z), any length > 0
  glm::vec3 head{0.0f, 1.6f, 0.0f};         // centre of the head (between the eyes), metres
  glm::vec3 headForward{0.0f, 0.0f, 1.0f};  // direction the face points
};

struct NamedCamera {
  std::string name;
  Camera camera;
};

struct CameraTargets {
  std::vector<NamedCamera> cameras;  // from the scene file; the first is the default
  std::vector<ActorFrame> actors;
};

// spec: "" (the first named camera, else `fallback`), "NAME", "follow:ACTOR" or "face:ACTOR".
// Throws gp::Error listing the names that exist when the name is unknown.
Camera chooseCamera(const std::string& spec, const CameraTargets& targets, const Camera& fallback);
// Checks a spec's syntax and names without building a camera (for option parsing before the
// first frame); throws like chooseCamera.
void validateCameraSpec(const std::string& spec, const CameraTargets& targets);

}  // namespace gp::render
