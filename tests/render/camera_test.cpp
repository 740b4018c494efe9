// Camera maths, mesh validation and the camera-by-name rules, without a GL context.
#include <gtest/gtest.h>

#include "comms/error.h"
#include "gui/render/camera.h"
#include "gui/render/camera_rig.h"
#include "gui/render/mesh.h"
#include "gui/render/progress_bar.h"

namespace gp::render {
namespace {

TEST(Camera, ScreenRayAndProjectionAreInverse) {
  Camera c;
  c.eye = {3.0f, 2.0f, 4.0f};
  c.target = {0.0f, 0.5f, 0.0f};
  const glm::ivec2 vp(640, 360);
  for (glm::vec2 px : {glm::vec2(10, 20), glm::vec2(320, 180), glm::vec2(600, 300)}) {
    const Ray r = screenRay(c, px, vp);
    const auto back = projectToPixel(c, r.origin + r.direction * 7.0f, vp);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR(back->x, px.x, 0.05f);
    EXPECT_NEAR(back->y, px.y, 0.05f);
  }
  // The target is at the centre; a point above it is higher on screen (smaller y).
  const auto centre = projectToPixel(c, c.target, vp);
  EXPECT_NEAR(centre->x, 320.0f, 0.01f);
  EXPECT_NEAR(centre->y, 180.0f, 0.01f);
  EXPECT_LT(projectToPixel(c, c.target + glm::vec3(0, 1, 0), vp)->y, 180.0f);
  // Behind the camera: no pixel.
  EXPECT_FALSE(projectToPixel(c, c.eye + (c.eye - c.target), vp).has_value());
}

TEST(Camera, OrbitYawZeroSitsOnPlusZAndGesturesMoveAsAPersonExpects) {
  Orbit o;
  o.yawDeg = 0;
  o.pitchDeg = 0;
  o.distance = 5;
  o.target = {1, 1, 1};
  Camera c = orbitCamera(o);
  EXPECT_NEAR(c.eye.x, 1.0f, 1e-5f);
  EXPECT_NEAR(c.eye.y, 1.0f, 1e-5f);
  EXPECT_NEAR(c.eye.z, 6.0f, 1e-5f);
  o.yawDeg = 90;  // anticlockwise from above: +z swings to +x
  c = orbitCamera(o);
  EXPECT_NEAR(c.eye.x, 6.0f, 1e-4f);
  EXPECT_NEAR(c.eye.z, 1.0f, 1e-4f);
  // Zoom in by one step is 10% closer; pitch is clamped short of the pole.
  EXPECT_NEAR(orbitZoom(o, 1).distance, 4.5f, 1e-5f);
  EXPECT_LT(orbitRotate(o, 0, 1e6f).pitchDeg, 89.01f);
  // Panning right by half a viewport moves the target along the camera's right vector.
  o.yawDeg = 0;
  const Orbit p = orbitPan(o, 100, 0, 200);
  EXPECT_LT(p.target.x, o.target.x);  // dragging the scene right moves the target left
  EXPECT_NEAR(p.target.y, o.target.y, 1e-5f);
  // Framing a 1 m sphere puts it at the distance where it fills the view.
  const Orbit f = orbitFrame(o, {0, 0, 0}, 1.0f);
  EXPECT_NEAR(f.distance, 1.0f / std::sin(glm::radians(22.5f)), 1e-3f);
}

TEST(Camera, OrbitFromCameraReproducesTheCamera) {
  Orbit o;
  o.yawDeg = -130;
  o.pitchDeg = 35;
  o.distance = 7;
  o.target = {1, 2, -3};
  o.fovyDeg = 30;
  const Camera c = orbitCamera(o);
  const Camera back = orbitCamera(orbitFromCamera(c));
  EXPECT_NEAR(glm::length(back.eye - c.eye), 0.0f, 1e-4f);
  EXPECT_NEAR(glm::length(back.target - c.target), 0.0f, 1e-6f);
  EXPECT_EQ(back.fovyDeg, 30.0f);
}

TEST(Camera, FollowIsBehindAndFaceIsInFront) {
  const glm::vec3 pos(2, 0, 3), fwd(1, 0, 0);
  const Camera f = followCamera(pos, fwd, 4.0f, 2.0f, 1.2f);
  EXPECT_NEAR(f.eye.x, -2.0f, 1e-5f);
  EXPECT_NEAR(f.eye.y, 2.0f, 1e-5f);
  EXPECT_NEAR(f.target.y, 1.2f, 1e-5f);
  const glm::vec3 head(2, 1.6f, 3);
  const Camera c = faceCamera(head, fwd, 0.7f);
  EXPECT_NEAR(c.eye.x, 2.7f, 1e-5f);
  EXPECT_EQ(c.target, head);
  // Looking straight down does not produce a degenerate view matrix.
  Camera down;
  down.eye = {0, 10, 0};
  down.target = {0, 0, 0};
  const glm::mat4 v = viewMatrix(down);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_TRUE(std::isfinite(v[i][j]));
}

TEST(Camera, GroundPlaneHit) {
  const auto h = hitGroundPlane({{0, 2, 0}, glm::normalize(glm::vec3(1, -1, 0))});
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->x, 2.0f, 1e-5f);
  EXPECT_FALSE(hitGroundPlane({{0, 2, 0}, {0, 1, 0}}).has_value());
}

TEST(CameraRig, NamesFollowAndFace) {
  CameraTargets t;
  Camera named;
  named.eye = {9, 9, 9};
  t.cameras.push_back({"top", named});
  t.actors.push_back({"ann", {1, 0, 0}, {0, 0, 1}, {1, 1.6f, 0.1f}, {0, 0, 1}});
  EXPECT_EQ(chooseCamera("", t, Camera{}).eye, named.eye);
  EXPECT_EQ(chooseCamera("top", t, Camera{}).eye, named.eye);
  EXPECT_LT(chooseCamera("follow:ann", t, Camera{}).eye.z, 0.0f);
  EXPECT_GT(chooseCamera("face:ann", t, Camera{}).eye.z, 0.1f);
  try {
    chooseCamera("follow:bob", t, Camera{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ann"), std::string::npos) << e.what();
  }
  EXPECT_THROW(chooseCamera("side", t, Camera{}), Error);
  Camera fallback;
  fallback.eye = {4, 4, 4};
  EXPECT_EQ(chooseCamera("", CameraTargets{}, fallback).eye, fallback.eye);
}

TEST(Mesh, ValidatesAndComputesNormals) {
  EXPECT_THROW(Mesh(MeshData{{{0, 0, 0}}, {}, {0, 0}}, "two"), Error);
  EXPECT_THROW(Mesh(MeshData{{{0, 0, 0}}, {}, {0, 0, 1}}, "range"), Error);
  EXPECT_THROW(Mesh(MeshData{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}}, {0, 1, 2}}, "normals"), Error);
  EXPECT_THROW(Mesh(MeshData{{{0, 0, 0}, {1, 0, NAN}, {0, 1, 0}}, {}, {0, 1, 2}}, "nan"), Error);
  const Mesh tri(MeshData{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {0, 1, 2}}, "tri");
  EXPECT_NEAR(tri.data().normals[0].z, 1.0f, 1e-6f);
  const Mesh a(MeshData{}), b(MeshData{});
  EXPECT_NE(a.id(), b.id());
  // Primitive boxes face outwards: every normal points away from the centre.
  const MeshPtr box = makeBox({1, 2, 3});
  const auto& d = box->data();
  for (size_t t = 0; t < d.indices.size(); t += 3) {
    const glm::vec3 p0 = d.positions[d.indices[t]], p1 = d.positions[d.indices[t + 1]], p2 = d.positions[d.indices[t + 2]];
    EXPECT_GT(glm::dot(glm::cross(p1 - p0, p2 - p0), (p0 + p1 + p2) / 3.0f), 0.0f);
  }
  for (const MeshPtr& m : {makeSphere(1.0f), makeCylinder(0.5f, 2.0f)}) {
    const auto& e = m->data();
    const glm::vec3 mid = (m->boundsMin() + m->boundsMax()) * 0.5f;
    for (size_t t = 0; t < e.indices.size(); t += 3) {
      const glm::vec3 p0 = e.positions[e.indices[t]], p1 = e.positions[e.indices[t + 1]], p2 = e.positions[e.indices[t + 2]];
      const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
      ASSERT_GT(glm::length(n), 1e-6f) << m->name() << " has a degenerate triangle " << t / 3;
      EXPECT_GT(glm::dot(n, (p0 + p1 + p2) / 3.0f - mid), 0.0f) << m->name() << " triangle " << t / 3;
    }
  }
}

TEST(ProgressBar, TextShowsFramesRateAndTimeLeft) {
  ProgressBar bar("render", 100, nullptr);
  EXPECT_FALSE(bar.enabled());  // no stream: never draws
  const std::string t = bar.text(25, 5.0, 20);
  EXPECT_NE(t.find("[#####...............]"), std::string::npos) << t;
  EXPECT_NE(t.find("25/100 frames"), std::string::npos) << t;
  EXPECT_NE(t.find("5.0 fps"), std::string::npos) << t;
  EXPECT_NE(t.find("0:15 left"), std::string::npos) << t;  // 75 frames at 5 fps
  EXPECT_NE(bar.text(0, 0.0).find("--:-- left"), std::string::npos);
}

}  // namespace
}  // namespace gp::render
