#include "gui/render/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace gp::render {

glm::mat4 viewMatrix(const Camera& c) {
  glm::vec3 up = c.up;
  const glm::vec3 dir = c.target - c.eye;
  // A view straight along `up` has no defined roll: pick another up so the matrix stays finite.
  if (glm::length(glm::cross(dir, up)) < 1e-6f * std::max(1e-6f, glm::length(dir))) up = glm::vec3(0, 0, -1);
  return glm::lookAt(c.eye, c.target, up);
}

glm::mat4 projectionMatrix(const Camera& c, float aspect) {
  return glm::perspective(glm::radians(c.fovyDeg), std::max(aspect, 1e-4f), c.nearM, c.farM);
}

Camera orbitCamera(const Orbit& o) {
  const float yaw = glm::radians(o.yawDeg), pitch = glm::radians(std::clamp(o.pitchDeg, -89.0f, 89.0f));
  const glm::vec3 offset(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  Camera c;
  c.target = o.target;
  c.eye = o.target + offset * o.distance;
  c.fovyDeg = o.fovyDeg;
  c.nearM = std::max(0.01f, o.distance * 0.01f);
  c.farM = std::max(500.0f, o.distance * 20.0f);
  return c;
}

Orbit orbitFromCamera(const Camera& c) {
  Orbit o;
  const glm::vec3 d = c.eye - c.target;
  o.target = c.target;
  o.distance = std::clamp(glm::length(d), 0.1f, 1000.0f);
  o.yawDeg = glm::degrees(std::atan2(d.x, d.z));
  o.pitchDeg = std::clamp(glm::degrees(std::asin(std::clamp(d.y / std::max(glm::length(d), 1e-6f), -1.0f, 1.0f))),
                          -89.0f, 89.0f);
  o.fovyDeg = c.fovyDeg;
  return o;
}

Orbit orbitRotate(Orbit o, float dx, float dy) {
  o.yawDeg -= dx * 0.3f;
  o.yawDeg = std::fmod(o.yawDeg, 360.0f);
  o.pitchDeg = std::clamp(o.pitchDeg + dy * 0.3f, -89.0f, 89.0f);
  return o;
}

Orbit orbitPan(Orbit o, float dx, float dy, float viewportHeightPx) {
  const Camera c = orbitCamera(o);
  const glm::vec3 fwd = glm::normalize(c.target - c.eye);
  const glm::vec3 right = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, fwd);
  // Metres per pixel at the target's depth, so the point under the cursor stays under it.
  const float mpp = 2.0f * o.distance * std::tan(glm::radians(o.fovyDeg) * 0.5f) / std::max(1.0f, viewportHeightPx);
  o.target += (-dx * right + dy * up) * mpp;
  return o;
}

Orbit orbitZoom(Orbit o, float steps) {
  o.distance = std::clamp(o.distance * std::pow(0.9f, steps), 0.1f, 1000.0f);
  return o;
}

Orbit orbitFrame(Orbit o, glm::vec3 centre, float radius) {
  o.target = centre;
  o.distance = std::clamp(std::max(radius, 0.05f) / std::sin(glm::radians(o.fovyDeg) * 0.5f), 0.1f, 1000.0f);
  return o;
}

namespace {
glm::vec3 horizontalUnit(glm::vec3 v) {
  v.y = 0.0f;
  const float len = glm::length(v);
  return len > 1e-6f ? v / len : glm::vec3(0, 0, 1);
}
}  // namespace

Camera followCamera(glm::vec3 position, glm::vec3 forward, float distance, float height, float lookHeight) {
  const glm::vec3 f = horizontalUnit(forward);
  Camera c;
  c.target = position + glm::vec3(0, lookHeight, 0);
  c.eye = position - f * distance + glm::vec3(0, height, 0);
  return c;
}

Camera faceCamera(glm::vec3 head, glm::vec3 facing, float distance, float fovyDeg) {
  const float len = glm::length(facing);
  const glm::vec3 f = len > 1e-6f ? facing / len : glm::vec3(0, 0, 1);
  Camera c;
  c.target = head;
  c.eye = head + f * distance;
  c.fovyDeg = fovyDeg;
  c.nearM = 0.02f;
  c.farM = 200.0f;
  return c;
}

Ray screenRay(const Camera& c, glm::vec2 px, glm::ivec2 vp) {
  const float aspect = float(vp.x) / float(std::max(1, vp.y));
  const glm::mat4 inv = glm::inverse(projectionMatrix(c, aspect) * viewMatrix(c));
  const float nx = 2.0f * px.x / float(vp.x) - 1.0f;
  const float ny = 1.0f - 2.0f * px.y / float(vp.y);
  glm::vec4 a = inv * glm::vec4(nx, ny, -1.0f, 1.0f);
  glm::vec4 b = inv * glm::vec4(nx, ny, 1.0f, 1.0f);
  a /= a.w;
  b /= b.w;
  // From the eye, so distances along the ray are distances from the viewer.
  return {c.eye, glm::normalize(glm::vec3(b - a))};
}

std::optional<glm::vec2> projectToPixel(const Camera& c, glm::vec3 world, glm::ivec2 vp) {
  const float aspect = float(vp.x) / float(std::max(1, vp.y));
  const glm::vec4 clip = projectionMatrix(c, aspect) * viewMatrix(c) * glm::vec4(world, 1.0f);
  if (clip.w <= 1e-6f) return std::nullopt;
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return glm::vec2((ndc.x + 1.0f) * 0.5f * float(vp.x), (1.0f - ndc.y) * 0.5f * float(vp.y));
}

std::optional<glm::vec3> hitGroundPlane(const Ray& r, float height) {
  if (std::abs(r.direction.y) < 1e-9f) return std::nullopt;
  const float t = (height - r.origin.y) / r.direction.y;
  if (t < 0.0f) return std::nullopt;
  return r.origin + r.direction * t;
}

}  // namespace gp::render
