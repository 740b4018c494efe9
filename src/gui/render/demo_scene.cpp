#include "gui/render/demo_scene.h"

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace gp::render {

namespace {

struct Shapes {
  MeshPtr box = makeBox(glm::vec3(0.5f));  // unit cube, scaled per item
  MeshPtr sphere = makeSphere(1.0f, 20, 10);
  MeshPtr cylinder = makeCylinder(1.0f, 1.0f, 20);
};

const Shapes& shapes() {
  static const Shapes s;  // built once: every frame shares the same meshes, so the GPU copy is kept
  return s;
}

glm::mat4 trs(glm::vec3 t, float yawDeg, glm::vec3 s) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
  m = glm::rotate(m, glm::radians(yawDeg), glm::vec3(0, 1, 0));
  return glm::scale(m, s);
}

}  // namespace

DemoFrame demoFrame(int frame) {
  const Shapes& sh = shapes();
  DemoFrame out;
  RenderScene& s = out.scene;
  uint32_t id = 1;
  // Static objects: a red box (the object looked at), a table, a post.
  s.items.push_back({sh.box, trs({1.5f, 0.4f, -1.0f}, 20, glm::vec3(0.8f)), {0.85f, 0.15f, 0.12f}, false, id++});
  s.items.push_back({sh.box, trs({-2.0f, 0.375f, 0.5f}, 0, {1.2f, 0.75f, 0.8f}), {0.55f, 0.38f, 0.22f}, false, id++});
  s.items.push_back({sh.cylinder, trs({0.0f, 0.0f, -3.0f}, 0, {0.12f, 3.0f, 0.12f}), {0.3f, 0.3f, 0.35f}, false, id++});

  // The walker: circles the origin anticlockwise (seen from above), radius 3 m, one lap per
  // demo length.
  const float t = float(frame) / float(kDemoFrameCount);
  const float ang = glm::two_pi<float>() * t;
  const float r = 3.0f;
  const glm::vec3 pos(r * std::sin(ang), 0.0f, r * std::cos(ang));
  const glm::vec3 fwd(std::cos(ang), 0.0f, -std::sin(ang));  // tangent of the circle
  const float yaw = glm::degrees(std::atan2(fwd.x, fwd.z));
  const uint32_t walkerId = id++;
  const glm::vec3 body(0.25f, 0.55f, 0.86f);
  const float swing = 0.25f * std::sin(glm::two_pi<float>() * t * 8.0f);  // legs, metres
  glm::mat4 base = trs(pos, yaw, glm::vec3(1.0f));
  auto part = [&](MeshPtr m, glm::vec3 p, glm::vec3 sc, glm::vec3 c) {
    s.items.push_back({m, base * glm::scale(glm::translate(glm::mat4(1.0f), p), sc), c, false, walkerId});
  };
  part(sh.box, {0.0f, 1.15f, 0.0f}, {0.42f, 0.6f, 0.24f}, body);                     // torso
  part(sh.box, {-0.11f, 0.42f, swing * 0.5f}, {0.14f, 0.84f, 0.16f}, {0.2f, 0.2f, 0.3f});  // legs
  part(sh.box, {0.11f, 0.42f, -swing * 0.5f}, {0.14f, 0.84f, 0.16f}, {0.2f, 0.2f, 0.3f});
  part(sh.box, {-0.28f, 1.15f, -swing * 0.4f}, {0.1f, 0.55f, 0.1f}, body);            // arms
  part(sh.box, {0.28f, 1.15f, swing * 0.4f}, {0.1f, 0.55f, 0.1f}, body);
  part(sh.sphere, {0.0f, 1.62f, 0.0f}, glm::vec3(0.12f), {0.93f, 0.78f, 0.65f});       // head
  // Eyes look at the red box: the pupils sit on the head sphere towards it.
  const glm::vec3 headW = glm::vec3(base * glm::vec4(0.0f, 1.62f, 0.0f, 1.0f));
  const glm::vec3 target(1.5f, 0.6f, -1.0f);
  const glm::vec3 gazeW = glm::normalize(target - headW);
  const glm::vec3 gazeL = glm::vec3(glm::inverse(base) * glm::vec4(gazeW, 0.0f));
  glm::vec3 look = glm::normalize(glm::vec3(gazeL.x, gazeL.y, std::max(gazeL.z, 0.3f)));
  for (float side : {-1.0f, 1.0f}) {
    const glm::vec3 eye = glm::vec3(0.045f * side, 1.65f, 0.1f);
    part(sh.sphere, eye, glm::vec3(0.025f), {0.97f, 0.97f, 0.97f});
    part(sh.sphere, eye + look * 0.02f, glm::vec3(0.011f), {0.05f, 0.05f, 0.08f});
  }

  // Overlays: gaze ray to the focus, and the path.
  const glm::vec3 eyesW = glm::vec3(base * glm::vec4(0.0f, 1.65f, 0.12f, 1.0f));
  s.lines.push_back({eyesW, target, {1.0f, 0.9f, 0.1f}, false, Overlay::Gaze});
  addCross(s.lines, target, 0.15f, {1.0f, 0.9f, 0.1f}, Overlay::Gaze, true);
  addCircle(s.lines, glm::vec3(0.0f, 0.01f, 0.0f), r, {0.1f, 0.6f, 0.2f}, Overlay::Path, 64);

  Orbit main;
  main.yawDeg = 25.0f;
  main.pitchDeg = 25.0f;
  main.distance = 10.0f;
  main.target = {0.0f, 0.8f, 0.0f};
  Orbit top = main;
  top.pitchDeg = 85.0f;
  top.distance = 14.0f;
  out.cameras.cameras = {{"main", orbitCamera(main)}, {"top", orbitCamera(top)}};
  const glm::vec3 headFwd = glm::vec3(base * glm::vec4(0, 0, 1, 0));
  const glm::vec3 betweenEyes = glm::vec3(base * glm::vec4(0.0f, 1.65f, 0.1f, 1.0f));
  out.cameras.actors = {{"walker", pos, fwd, betweenEyes, headFwd}};
  s.camera = out.cameras.cameras.front().camera;
  return out;
}

}  // namespace gp::render
