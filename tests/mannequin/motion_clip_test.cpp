// MotionClip interpolation and MotionPlayer playback/blending.
#include <gtest/gtest.h>

#include <cmath>

#include "comms/error.h"
#include "mannequin/motion_clip.h"

using namespace gp;

namespace {
Skeleton twoJoints() {
  Skeleton s;
  s.add("root", -1, glm::vec3(0));
  s.add("tip", 0, glm::vec3(0, 1, 0));
  return s;
}
Pose poseAt(const Skeleton& s, glm::vec3 t, float yawDeg) {
  Pose p = Pose::rest(s);
  p.translation[0] = t;
  p.rotation[0] = glm::angleAxis(glm::radians(yawDeg), glm::vec3(0, 1, 0));
  return p;
}
}  // namespace

TEST(MotionClip, KeysAreHitExactlyAndUnevenSpacingIsSmooth) {
  const Skeleton s = twoJoints();
  MotionClip c(s);
  const float times[] = {0.0f, 0.1f, 0.5f, 0.6f, 1.5f};
  for (int i = 0; i < 5; ++i) c.addKey(times[i], poseAt(s, glm::vec3(static_cast<float>(i), 0, 0), 30.0f * static_cast<float>(i)));
  for (int i = 0; i < 5; ++i) {
    const Pose p = c.sample(times[i]);
    EXPECT_NEAR(p.translation[0].x, static_cast<float>(i), 1e-5f);
    EXPECT_NEAR(std::fabs(glm::dot(p.rotation[0], glm::angleAxis(glm::radians(30.0f * i), glm::vec3(0, 1, 0)))), 1.0f, 1e-6f);
  }
  // Velocity is continuous across keys (C1): compare one-sided finite differences at each interior key.
  for (int i = 1; i < 4; ++i) {
    const float h = 1e-3f, t = times[i];
    const float vl = (c.sample(t).translation[0].x - c.sample(t - h).translation[0].x) / h;
    const float vr = (c.sample(t + h).translation[0].x - c.sample(t).translation[0].x) / h;
    EXPECT_NEAR(vl, vr, 0.05f * std::max(1.0f, std::fabs(vl))) << "key " << i;
    const float al = glm::degrees(2 * std::acos(std::min(1.0f, std::fabs(glm::dot(c.sample(t).rotation[0], c.sample(t - h).rotation[0]))))) / h;
    const float ar = glm::degrees(2 * std::acos(std::min(1.0f, std::fabs(glm::dot(c.sample(t + h).rotation[0], c.sample(t).rotation[0]))))) / h;
    EXPECT_NEAR(al, ar, 0.08f * std::max(1.0f, al)) << "key " << i;
  }
}

TEST(MotionClip, RotationsTakeTheShortWayEvenAcrossEulerWraps) {
  const Skeleton s = twoJoints();
  MotionClip c(s);
  c.addKey(0, poseAt(s, glm::vec3(0), 179.0f));
  c.addKey(1, poseAt(s, glm::vec3(0), -179.0f));  // 2 degrees apart, not 358
  const Pose mid = c.sample(0.5f);
  EXPECT_NEAR(std::fabs(glm::dot(mid.rotation[0], glm::angleAxis(glm::radians(180.0f), glm::vec3(0, 1, 0)))), 1.0f, 1e-5f);
}

TEST(MotionClip, LoopWrapsAndOnceHolds) {
  const Skeleton s = twoJoints();
  MotionClip c(s);
  c.addKey(0, poseAt(s, glm::vec3(0), 0));
  c.addKey(1, poseAt(s, glm::vec3(1, 0, 0), 0));
  c.addKey(2, poseAt(s, glm::vec3(0), 0));
  EXPECT_NEAR(c.sample(3.0f, Playback::Loop).translation[0].x, 1.0f, 1e-5f);
  EXPECT_NEAR(c.sample(3.0f, Playback::Once).translation[0].x, 0.0f, 1e-5f);
  EXPECT_NEAR(c.sample(-1.0f, Playback::Loop).translation[0].x, 1.0f, 1e-5f);
  EXPECT_THROW(c.addKey(1.5f, poseAt(s, glm::vec3(0), 0)), Error);
  EXPECT_EQ(c.keyCount(), 3);
  Pose bad = poseAt(s, glm::vec3(NAN), 0);
  EXPECT_THROW(c.addKey(5, bad), Error);
}

TEST(MotionPlayer, StartsStopsAndBlendsClips) {
  const Skeleton s = twoJoints();
  auto a = std::make_shared<MotionClip>(s), b = std::make_shared<MotionClip>(s);
  a->addKey(0, poseAt(s, glm::vec3(0), 0));
  a->addKey(1, poseAt(s, glm::vec3(0), 0));
  b->addKey(0, poseAt(s, glm::vec3(2, 0, 0), 90));
  b->addKey(1, poseAt(s, glm::vec3(2, 0, 0), 90));
  MotionPlayer pl;
  pl.play({a, 0.0f, 10.0f, Playback::Loop, 0.0f, 0.0f});
  pl.play({b, 2.0f, 4.0f, Playback::Once, 0.0f, 0.5f});
  Pose p;
  EXPECT_FALSE(pl.sample(-1.0f, p));
  ASSERT_TRUE(pl.sample(1.0f, p));
  EXPECT_NEAR(p.translation[0].x, 0.0f, 1e-6f);
  ASSERT_TRUE(pl.sample(2.25f, p));  // halfway through the blend (smoothstep(0.5) = 0.5)
  EXPECT_NEAR(p.translation[0].x, 1.0f, 1e-5f);
  ASSERT_TRUE(pl.sample(3.0f, p));   // fully b (held after its end)
  EXPECT_NEAR(p.translation[0].x, 2.0f, 1e-5f);
  ASSERT_TRUE(pl.sample(5.0f, p));   // b stopped: a again
  EXPECT_NEAR(p.translation[0].x, 0.0f, 1e-6f);
  EXPECT_FALSE(pl.sample(10.0f, p));
}
