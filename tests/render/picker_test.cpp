// Picking against the drawn meshes: a click on an object's pixels returns that object.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "gui/render/picker.h"

namespace gp::render {
namespace {

RenderScene twoBoxes() {
  RenderScene s;
  s.camera.eye = {0, 1, 6};
  s.camera.target = {0, 0.5f, 0};
  const MeshPtr box = makeBox(glm::vec3(0.5f));
  s.items.push_back({box, glm::translate(glm::mat4(1.0f), {0, 0.5f, 0}), {1, 0, 0}, false, 11});   // near
  s.items.push_back({box, glm::translate(glm::mat4(1.0f), {0, 0.5f, -3}) * glm::scale(glm::mat4(1.0f), glm::vec3(3.0f)),
                     {0, 1, 0}, false, 22});                                                           // far, big
  s.items.push_back({box, glm::translate(glm::mat4(1.0f), {-2.5f, 0.5f, 0}), {0, 0, 1}, false, 0});  // not pickable
  return s;
}

TEST(Picker, ClickOnAnObjectReturnsItAndTheNearestWins) {
  const RenderScene s = twoBoxes();
  Picker p;
  p.build(s);
  EXPECT_EQ(p.triangleCount(), 24u);
  const glm::ivec2 vp(400, 300);
  const auto nearPx = projectToPixel(s.camera, {0, 0.5f, 0.5f}, vp);
  const auto hit = p.pick(s.camera, *nearPx, vp);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->pickId, 11u);
  EXPECT_EQ(hit->itemIndex, 0u);
  EXPECT_NEAR(hit->point.z, 0.5f, 1e-3f);  // on the front face
  EXPECT_NEAR(hit->normal.z, 1.0f, 1e-4f);
  EXPECT_NEAR(hit->distance, glm::length(hit->point - s.camera.eye), 1e-3f);
  // Beside the near box but on the big far one.
  const auto farPx = projectToPixel(s.camera, {1.2f, 0.5f, -1.5f}, vp);
  const auto hit2 = p.pick(s.camera, *farPx, vp);
  ASSERT_TRUE(hit2.has_value());
  EXPECT_EQ(hit2->pickId, 22u);
  // The sky, and an object without a pick id, give nothing.
  EXPECT_FALSE(p.pick(s.camera, {5, 5}, vp).has_value());
  const auto blue = projectToPixel(s.camera, {-2.5f, 0.5f, 0.5f}, vp);
  const auto hit3 = p.pick(s.camera, *blue, vp);
  EXPECT_TRUE(!hit3.has_value() || hit3->pickId != 0u);
}

TEST(Picker, RebuildFollowsTheScene) {
  RenderScene s = twoBoxes();
  Picker p;
  p.build(s);
  const glm::ivec2 vp(400, 300);
  const auto px = projectToPixel(s.camera, {0, 0.5f, 0.5f}, vp);
  s.items[0].model = glm::translate(glm::mat4(1.0f), {0, 5.0f, 0});  // moved out of the way
  p.build(s);
  const auto hit = p.pick(s.camera, *px, vp);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->pickId, 22u);
  EXPECT_FALSE(Picker().pick(s.camera, *px, vp).has_value());  // never built: nothing to hit
}

}  // namespace
}  // namespace gp::render
