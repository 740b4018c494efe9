#include "gui/render/camera_rig.h"

#include "comms/error.h"

namespace gp::render {

namespace {

std::string list(const CameraTargets& t, bool actors) {
  std::string s;
  if (actors) {
    for (const auto& a : t.actors) s += (s.empty() ? "" : ", ") + a.name;
  } else {
    for (const auto& c : t.cameras) s += (s.empty() ? "" : ", ") + c.name;
  }
  return s.empty() ? "(none)" : s;
}

const ActorFrame& findActor(const std::string& spec, const std::string& name, const CameraTargets& t) {
  for (const auto& a : t.actors)
    if (a.name == name) return a;
  throw Error("--camera '" + spec + "': no actor named '" + name + "'; actors: " + list(t, true));
}

}  // namespace

Camera chooseCamera(const std::string& spec, const CameraTargets& t, const Camera& fallback) {
  if (spec.empty()) return t.cameras.empty() ? fallback : t.cameras.front().camera;
  if (spec.rfind("follow:", 0) == 0) {
    const ActorFrame& a = findActor(spec, spec.substr(7), t);
    return followCamera(a.position, a.forward);
  }
  if (spec.rfind("face:", 0) == 0) {
    const ActorFrame& a = findActor(spec, spec.substr(5), t);
    return faceCamera(a.head, a.headForward);
  }
  for (const auto& c : t.cameras)
    if (c.name == spec) return c.camera;
  throw Error("--camera '" + spec + "': no camera of that name; cameras: " + list(t, false) +
              "; or follow:ACTOR / face:ACTOR with actors: " + list(t, true));
}

void validateCameraSpec(const std::string& spec, const CameraTargets& t) { (void)chooseCamera(spec, t, Camera{}); }

}  // namespace gp::render
