// Collision detector, time-to-contact, body-scaled measures and the periphery test (thesis 3.5.1)
// against analytic cases. The actor walks at 1.4 m/s along +z from the origin and fixates for
// 0.6 s (15 frames at 25 fps).
#include <gtest/gtest.h>

#include <cmath>

#include "comms/error.h"
#include "world/vision/collision_detector.h"
#include "world/vision/periphery.h"
#include "world/vision/time_to_contact.h"

using namespace gp::vision;

namespace {

constexpr float kSpeed = 1.4f, kFix = 0.6f, kEyeY = 1.6f;

ViewerState walker(float t, float yawDeg = 0.0f) {
  const glm::vec3 dir(std::sin(glm::radians(yawDeg)), 0.0f, std::cos(glm::radians(yawDeg)));
  return {glm::vec3(0.0f, kEyeY, 0.0f) + dir * (kSpeed * t), yawDeg, dir * kSpeed};
}

PointState mover(glm::vec3 p0, glm::vec3 v, float t) { return {p0 + v * t, v}; }

CollisionJudgement judgePoint(glm::vec3 p0, glm::vec3 v, const CollisionParams& params = {}) {
  return judgeCollision(walker(0), walker(kFix), mover(p0, v, 0), mover(p0, v, kFix), params);
}

CollisionJudgement judgeBox(const OrientedBox& b0, glm::vec3 v, const CollisionParams& params = {}, float yawDeg = 0.0f) {
  OrientedBox b1 = b0;
  b1.position += v * kFix;
  return judgeCollision(walker(0, yawDeg), walker(kFix, yawDeg), b0, b1, v, params);
}

}  // namespace

TEST(VisionCollision, BearingIsRelativeToTheHeadingAndPositiveTowardsPlusX) {
  EXPECT_NEAR(bearingDeg(glm::vec3(0), 0.0f, glm::vec3(1, 0, 1)), 45.0f, 1e-4f);
  EXPECT_NEAR(bearingDeg(glm::vec3(0), 0.0f, glm::vec3(-1, 0, 1)), -45.0f, 1e-4f);
  EXPECT_NEAR(bearingDeg(glm::vec3(0), 90.0f, glm::vec3(1, 5, 0)), 0.0f, 1e-4f);  // height is ignored
  EXPECT_NEAR(bearingDeg(glm::vec3(0), 170.0f, glm::vec3(-1, 0, -5.67f)), 20.0f, 0.01f);  // wraps past 180
}

TEST(VisionCollision, CrossingPathsThatMeetAreACollision) {
  // The object reaches (0, 0, 7) at t = 5 s, when the actor does: the bearing stays at 45 degrees.
  const auto j = judgePoint(glm::vec3(7, 0, 7), glm::vec3(-1.4f, 0, 0));
  EXPECT_EQ(j.verdict, CollisionVerdict::Collision);
  EXPECT_NEAR(j.bearingStartDeg, 45.0f, 1e-3f);
  EXPECT_NEAR(j.bearingChangeDeg, 0.0f, 1e-3f);
  ASSERT_TRUE(j.ttc.seconds.has_value());
  EXPECT_NEAR(*j.ttc.seconds, 5.0f - kFix, 1e-3f);
  EXPECT_TRUE(j.collision());
}

TEST(VisionCollision, AFasterCrosserPassesInFrontAndASlowerOneBehind) {
  // Twice as fast: it crosses x = 0 at t = 2.5 s, when the actor is only at z = 3.5.
  const auto front = judgePoint(glm::vec3(7, 0, 7), glm::vec3(-2.8f, 0, 0));
  EXPECT_EQ(front.verdict, CollisionVerdict::PassInFront);
  EXPECT_LT(front.bearingChangeDeg, -1.0f);
  // Half as fast: it crosses at t = 10 s, long after the actor has gone by.
  const auto behind = judgePoint(glm::vec3(7, 0, 7), glm::vec3(-0.7f, 0, 0));
  EXPECT_EQ(behind.verdict, CollisionVerdict::PassBehind);
  EXPECT_GT(behind.bearingChangeDeg, 1.0f);
  // Mirrored onto the other side the same holds.
  EXPECT_EQ(judgePoint(glm::vec3(-7, 0, 7), glm::vec3(2.8f, 0, 0)).verdict, CollisionVerdict::PassInFront);
  EXPECT_EQ(judgePoint(glm::vec3(-7, 0, 7), glm::vec3(0.7f, 0, 0)).verdict, CollisionVerdict::PassBehind);
}

TEST(VisionCollision, RoughlyTheSameIsAParameter) {
  // 10 % faster than the colliding speed: a near miss in front, 0.7 m ahead of the actor.
  const auto j = judgePoint(glm::vec3(7, 0, 7), glm::vec3(-1.54f, 0, 0));
  ASSERT_GT(std::abs(j.bearingChangeDeg), 0.3f);
  ASSERT_LT(std::abs(j.bearingChangeDeg), 3.0f);
  CollisionParams loose;
  loose.sameAngleDeg = 3.0f;
  CollisionParams strict;
  strict.sameAngleDeg = 0.3f;
  EXPECT_EQ(judgePoint(glm::vec3(7, 0, 7), glm::vec3(-1.54f, 0, 0), loose).verdict, CollisionVerdict::Collision);
  EXPECT_EQ(judgePoint(glm::vec3(7, 0, 7), glm::vec3(-1.54f, 0, 0), strict).verdict, CollisionVerdict::PassInFront);
}

TEST(VisionCollision, AStaticObjectOnTheHeadingIsACollisionWhateverTheHeading) {
  const glm::vec3 ahead = glm::vec3(std::sin(glm::radians(30.0f)), 0, std::cos(glm::radians(30.0f))) * 10.0f;
  const auto j = judgeCollision(walker(0, 30), walker(kFix, 30), PointState{ahead, {}}, PointState{ahead, {}});
  EXPECT_EQ(j.verdict, CollisionVerdict::Collision);
  ASSERT_TRUE(j.ttc.seconds.has_value());
  EXPECT_NEAR(*j.ttc.seconds, (10.0f - kSpeed * kFix) / kSpeed, 1e-3f);
  // A static object off the path drifts away from the heading: the actor passes it.
  const auto beside = judgeCollision(walker(0), walker(kFix), PointState{glm::vec3(2, 0, 10), {}}, PointState{glm::vec3(2, 0, 10), {}});
  EXPECT_EQ(beside.verdict, CollisionVerdict::PassBehind);
}

TEST(VisionCollision, RecedingObjectsAreNotCollisionsAndHaveNegativeTTC) {
  // Straight ahead and constant bearing, but running away faster than the actor walks.
  const auto j = judgePoint(glm::vec3(0, 0, 5), glm::vec3(0, 0, 3.0f));
  EXPECT_EQ(j.verdict, CollisionVerdict::NotApproaching);
  ASSERT_TRUE(j.ttc.seconds.has_value());
  EXPECT_NEAR(j.ttc.closingSpeed, kSpeed - 3.0f, 1e-4f);
  const float d = 5.0f + (3.0f - kSpeed) * kFix;
  EXPECT_NEAR(*j.ttc.seconds, d / (kSpeed - 3.0f), 1e-3f);
  EXPECT_LT(*j.ttc.seconds, 0.0f);
}

TEST(VisionCollision, ZeroRelativeVelocityHasNoTimeToContact) {
  // Walking side by side: the bearing is constant, but nothing is getting closer.
  const auto j = judgePoint(glm::vec3(1, 0, 0), glm::vec3(0, 0, kSpeed));
  EXPECT_EQ(j.verdict, CollisionVerdict::NotApproaching);
  EXPECT_FALSE(j.ttc.seconds.has_value());
  EXPECT_TRUE(std::isfinite(j.ttc.closingSpeed));
  const auto t = timeToContact(glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 0, 4), glm::vec3(1, 0, 0));
  EXPECT_FALSE(t.seconds.has_value());
  EXPECT_FLOAT_EQ(t.distance, 4.0f);
}

TEST(VisionCollision, AnObjectAtTheEyeIsInContact) {
  const auto j = judgeCollision(walker(0), walker(kFix), PointState{walker(0).eye, {}}, PointState{walker(kFix).eye, {0, 0, kSpeed}});
  EXPECT_EQ(j.verdict, CollisionVerdict::InContact);
  ASSERT_TRUE(j.ttc.seconds.has_value());
  EXPECT_EQ(*j.ttc.seconds, 0.0f);
  const auto t = timeToContact(glm::vec3(1, 2, 3), glm::vec3(0), glm::vec3(1, 2, 3), glm::vec3(5, 0, 0));
  ASSERT_TRUE(t.seconds.has_value());
  EXPECT_EQ(*t.seconds, 0.0f);
  EXPECT_TRUE(std::isfinite(t.closingSpeed));
  EXPECT_NO_THROW(bearingDeg(glm::vec3(0), 0, glm::vec3(0)));
  EXPECT_EQ(bearingDeg(glm::vec3(0), 0, glm::vec3(0)), 0.0f);
}

TEST(VisionCollision, TimeToContactIsDistanceOverClosingSpeed) {
  const auto t = timeToContact(glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 0, 10), glm::vec3(0, 0, -1));
  EXPECT_FLOAT_EQ(t.distance, 10.0f);
  EXPECT_FLOAT_EQ(t.closingSpeed, 2.0f);
  ASSERT_TRUE(t.seconds.has_value());
  EXPECT_FLOAT_EQ(*t.seconds, 5.0f);
  // Only the component along the line of sight counts.
  const auto side = timeToContact(glm::vec3(0), glm::vec3(0), glm::vec3(3, 0, 4), glm::vec3(-3, 0, 0));
  EXPECT_NEAR(side.closingSpeed, 9.0f / 5.0f, 1e-5f);
  EXPECT_THROW(timeToContact(glm::vec3(NAN), glm::vec3(0), glm::vec3(1), glm::vec3(0)), gp::Error);
}

TEST(VisionCollision, ALongCarCanHitWithItsRearWhileItsCentrePassesInFront) {
  // A 4.2 m car crossing at walking speed. Its centre crosses x = 0 when the actor is at z = 5,
  // ahead of it, but its rear end still reaches the actor's path as the actor gets there.
  const OrientedBox car = OrientedBox::fromYaw(glm::vec3(5, 0, 7), 90.0f, glm::vec3(0.9f, 0.7f, 2.1f));
  CollisionParams pointOnly;
  pointOnly.largeObjectAngleDeg = 180.0f;
  const auto asPoint = judgeBox(car, glm::vec3(-kSpeed, 0, 0), pointOnly);
  EXPECT_FALSE(asPoint.largeObject);
  EXPECT_EQ(asPoint.verdict, CollisionVerdict::PassInFront);
  const auto extreme = judgeBox(car, glm::vec3(-kSpeed, 0, 0));
  EXPECT_TRUE(extreme.largeObject);
  EXPECT_GT(extreme.subtendedStartDeg, 20.0f);
  EXPECT_LT(extreme.extremeChangeDeg[0] * extreme.extremeChangeDeg[1], 0.0f);
  EXPECT_EQ(extreme.verdict, CollisionVerdict::Collision);
  CollisionParams peper;
  peper.largeTest = LargeObjectTest::PeperRatio;
  const auto ratio = judgeBox(car, glm::vec3(-kSpeed, 0, 0), peper);
  ASSERT_TRUE(ratio.peperRatio.has_value());
  EXPECT_LT(std::abs(*ratio.peperRatio), 0.5f);
  EXPECT_EQ(ratio.verdict, CollisionVerdict::Collision);
  // Twice as fast the whole car is across before the actor arrives.
  for (const CollisionParams& p : {CollisionParams{}, peper}) {
    const auto fast = judgeBox(OrientedBox::fromYaw(glm::vec3(9, 0, 7), 90.0f, glm::vec3(0.9f, 0.7f, 2.1f)), glm::vec3(-2.8f, 0, 0), p);
    EXPECT_TRUE(fast.largeObject);
    EXPECT_EQ(fast.verdict, CollisionVerdict::PassInFront) << toString(fast.verdict);
  }
}

TEST(VisionCollision, ALongWallApproachedObliquely) {
  // A 40 m wall along x, 10 m ahead; the actor walks at 40 degrees to its normal.
  const OrientedBox wall = OrientedBox::fromYaw(glm::vec3(0, 0, 10), 0.0f, glm::vec3(20.0f, 1.0f, 0.1f));
  CollisionParams peper;
  peper.largeTest = LargeObjectTest::PeperRatio;
  for (const CollisionParams& p : {CollisionParams{}, peper}) {
    const auto j = judgeBox(wall, glm::vec3(0), p, 40.0f);
    EXPECT_TRUE(j.largeObject);
    EXPECT_EQ(j.verdict, CollisionVerdict::Collision) << toString(j.verdict);
    // TTC to the wall's near face along its normal: (9.9 - z_end) / (1.4 cos 40).
    const float c = std::cos(glm::radians(40.0f));
    ASSERT_TRUE(j.ttc.seconds.has_value());
    EXPECT_NEAR(*j.ttc.seconds, (9.9f - kSpeed * kFix * c) / (kSpeed * c), 1e-3f);
    // The wall's centre drifts off to the left, so a point test alone would miss the collision.
    EXPECT_LT(j.bearingChangeDeg, -1.0f);
  }
  // A wall that ends 0.4 m short of the actor's path: no collision by either test.
  const float hit = 9.9f * std::tan(glm::radians(40.0f));  // where the path meets the near face
  const OrientedBox shortWall = OrientedBox::fromYaw(glm::vec3(hit - 0.4f - 10.0f, 0, 10), 0.0f, glm::vec3(10.0f, 1.0f, 0.1f));
  for (const CollisionParams& p : {CollisionParams{}, peper}) {
    const auto j = judgeBox(shortWall, glm::vec3(0), p, 40.0f);
    EXPECT_TRUE(j.largeObject);
    EXPECT_NE(j.verdict, CollisionVerdict::Collision);
  }
  // Walking away from it, or along it, is not approaching.
  EXPECT_EQ(judgeBox(wall, glm::vec3(0), {}, 180.0f).verdict, CollisionVerdict::NotApproaching);
  EXPECT_EQ(judgeBox(wall, glm::vec3(0), {}, 90.0f).verdict, CollisionVerdict::NotApproaching);
}

TEST(VisionCollision, AnEyeInsideABoxIsInContact) {
  const OrientedBox around = OrientedBox::fromYaw(glm::vec3(0, 0, 0.5f), 0.0f, glm::vec3(1, 1, 1));
  const auto j = judgeBox(around, glm::vec3(0));
  EXPECT_EQ(j.verdict, CollisionVerdict::InContact);
  ASSERT_TRUE(j.ttc.seconds.has_value());
  EXPECT_EQ(*j.ttc.seconds, 0.0f);
}

TEST(VisionCollision, BadParametersAndInputAreRejected) {
  CollisionParams bad;
  bad.sameAngleDeg = -1.0f;
  EXPECT_THROW(judgePoint(glm::vec3(7, 0, 7), glm::vec3(0), bad), gp::Error);
  bad = {};
  bad.peperLimit = NAN;
  EXPECT_THROW(judgePoint(glm::vec3(7, 0, 7), glm::vec3(0), bad), gp::Error);
  EXPECT_THROW(judgePoint(glm::vec3(7, NAN, 7), glm::vec3(0)), gp::Error);
  OrientedBox flat = OrientedBox::fromYaw(glm::vec3(0, 0, 5), 0, glm::vec3(1, 0, 1));
  EXPECT_THROW(judgeBox(flat, glm::vec3(0)), gp::Error);
}

TEST(VisionBodyScaled, HeightInLegLengthsAndDistanceInStrides) {
  EXPECT_FLOAT_EQ(heightInLegLengths(0.45f, 0.9f), 0.5f);
  EXPECT_FLOAT_EQ(distanceInStrides(7.0f, 1.4f), 5.0f);
  const auto ttc = timeToContact(glm::vec3(0), glm::vec3(0, 0, 1.4f), glm::vec3(0, 0, 7), glm::vec3(0));
  ASSERT_TRUE(timeInSteps(ttc, 0.5f).has_value());
  EXPECT_NEAR(*timeInSteps(ttc, 0.5f), 10.0f, 1e-4f);
  EXPECT_FALSE(timeInSteps(TimeToContact{}, 0.5f).has_value());
  EXPECT_THROW(heightInLegLengths(0.5f, 0.0f), gp::Error);
  EXPECT_THROW(distanceInStrides(1.0f, -1.0f), gp::Error);
  EXPECT_THROW(distanceInStrides(NAN, 1.0f), gp::Error);
  EXPECT_THROW(timeInSteps(ttc, 0.0f), gp::Error);
}

TEST(VisionPeriphery, WithinNinetyDegreesOfTheCentreOfGaze) {
  const glm::vec3 eye(0, 1.6f, 0), gaze(0, 0, 1);
  EXPECT_TRUE(inPeripheralVision(eye, gaze, glm::vec3(0, 1.6f, 5)));
  EXPECT_TRUE(inPeripheralVision(eye, gaze, glm::vec3(5, 1.6f, 0.01f)));    // 89.9 degrees
  EXPECT_FALSE(inPeripheralVision(eye, gaze, glm::vec3(5, 1.6f, -0.01f)));  // 90.1 degrees
  EXPECT_FALSE(inPeripheralVision(eye, gaze, glm::vec3(0, 1.6f, -5)));
  EXPECT_TRUE(inPeripheralVision(eye, gaze, glm::vec3(0, 10, 0.1f)));  // overhead, just in front
  EXPECT_NEAR(*angleFromGazeDeg(eye, glm::vec3(0, 0, 3), glm::vec3(1, 1.6f, 1)), 45.0f, 1e-4f);
  EXPECT_FALSE(inPeripheralVision(eye, gaze, glm::vec3(1, 1.6f, 1), 30.0f));
  EXPECT_TRUE(inPeripheralVision(eye, gaze, eye));  // at the eye
  EXPECT_FALSE(angleFromGazeDeg(eye, gaze, eye).has_value());
  EXPECT_THROW(inPeripheralVision(eye, glm::vec3(0), glm::vec3(1)), gp::Error);
  EXPECT_THROW(inPeripheralVision(eye, gaze, glm::vec3(NAN)), gp::Error);
}
