#pragma once
// Cameras as plain data plus the maths that places them: look-at/perspective matrices, the
// viewer's orbit/pan/zoom, a follow camera behind an actor and a close-up on an actor's face,
// and projection to and from pixels. Units: metres and degrees; y up; pixels have (0,0) at the
// top-left of the viewport, x right, y down (as the mouse and image rows do).
#include <glm/glm.hpp>
#include <optional>

namespace gp::render {

struct Camera {
  glm::vec3 eye{0.0f, 1.6f, 6.0f};  // metres
  glm::vec3 target{0.0f, 1.0f, 0.0f};  // metres; the point looked at
  glm::vec3 up{0.0f, 1.0f, 0.0f};   // need not be orthogonal to the view direction
  float fovyDeg = 45.0f;            // vertical field of view, degrees, (1, 170)
  float nearM = 0.05f;              // metres, > 0
  float farM = 500.0f;              // metres, > nearM
};

glm::mat4 viewMatrix(const Camera& c);
glm::mat4 projectionMatrix(const Camera& c, float aspect);  // aspect = width / height

// Orbit about a target: yaw 0 looks along -z (camera on the +z side), positive yaw turns the
// camera anticlockwise seen from above; pitch positive = above the target, clamped to (-89, 89).
struct Orbit {
  float yawDeg = 20.0f;
  float pitchDeg = 20.0f;
  float distance = 8.0f;  // metres, clamped to [0.1, 1000]
  glm::vec3 target{0.0f, 1.0f, 0.0f};
  float fovyDeg = 45.0f;
};
Camera orbitCamera(const Orbit& o);
// The orbit that sees what `c` sees (its eye, target and field of view), so that a named,
// follow or face camera can be taken over by the mouse without a jump.
Orbit orbitFromCamera(const Camera& c);
// Mouse gestures, in pixels of movement over a viewport `viewportHeightPx` tall.
Orbit orbitRotate(Orbit o, float dxPx, float dyPx);              // 0.3 degrees per pixel
Orbit orbitPan(Orbit o, float dxPx, float dyPx, float viewportHeightPx);  // target follows the cursor
Orbit orbitZoom(Orbit o, float wheelSteps);                      // +1 step = 10% closer
// Puts the target at `centre` and the distance so a sphere of `radius` fills the view.
Orbit orbitFrame(Orbit o, glm::vec3 centre, float radius);

// Behind and above an actor at `position` (its feet) facing `forward` (+z of the actor; only
// the horizontal part is used), looking at a point `lookHeight` above its feet.
Camera followCamera(glm::vec3 position, glm::vec3 forward, float distance = 4.0f, float height = 2.0f,
                    float lookHeight = 1.2f);
// In front of a head at `head` whose face points along `facing`, at `distance` metres, looking
// back at the head with a narrow lens, so eye movements are visible.
Camera faceCamera(glm::vec3 head, glm::vec3 facing, float distance = 0.7f, float fovyDeg = 30.0f);

struct Ray {
  glm::vec3 origin;
  glm::vec3 direction;  // unit
};
// The ray from the eye through pixel `px` (may be fractional; pixel centres at +0.5).
Ray screenRay(const Camera& c, glm::vec2 px, glm::ivec2 viewport);
// The pixel a world point projects to, or nothing if it is behind the camera.
std::optional<glm::vec2> projectToPixel(const Camera& c, glm::vec3 world, glm::ivec2 viewport);
// Where a ray meets the horizontal plane y = `height` in front of its origin.
std::optional<glm::vec3> hitGroundPlane(const Ray& r, float height = 0.0f);

}  // namespace gp::render
