// Two-bone IK, joint limits, torso twist and eye aiming on the mannequin.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/random.h"
#include "mannequin/eyes.h"
#include "mannequin/ik.h"

using namespace gp;

namespace {
// The kernel's keyed generator with a fixed key keeps these geometric sweeps reproducible.
struct Rng {
  uint64_t draw = 0;
  float uni(float a, float b) { return a + (b - a) * static_cast<float>(unitDouble(keyedRandom(7, nameKey("ik_test"), 0, 0, draw++))); }
  glm::vec3 dir() {
    for (;;) {
      glm::vec3 v(uni(-1, 1), uni(-1, 1), uni(-1, 1));
      const float l = glm::length(v);
      if (l > 0.05f && l <= 1) return v / l;
    }
  }
};
const Limb kLimbs[] = {Limb::LeftArm, Limb::RightArm, Limb::LeftLeg, Limb::RightLeg};
}  // namespace

TEST(Ik, ReachableTargetsAreReachedWithinAMillimetre) {
  const Skeleton s = Skeleton::mannequin();
  Rng r;
  for (Limb limb : kLimbs) {
    const TwoBoneChain c = limbChain(s, limb);
    const Pose rest = Pose::rest(s);
    const auto w = forwardKinematics(s, rest);
    const glm::vec3 A = w[static_cast<size_t>(c.upper)].translation;
    const float l1 = glm::length(s[c.mid].offset), l2 = glm::length(s[c.end].offset);
    const float dmin = std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(glm::radians(c.maxBendDeg)));
    for (int i = 0; i < 5000; ++i) {
      Pose p = rest;
      const glm::vec3 target = A + r.dir() * r.uni(dmin * 1.001f, (l1 + l2) * 0.999f);
      const glm::vec3 pole = A + r.dir() * 0.5f;
      const IkResult res = solveLimb(s, p, limb, target, pole);
      ASSERT_TRUE(res.reached) << i;
      const auto pw = jointPositions(s, p);
      ASSERT_LT(glm::distance(pw[static_cast<size_t>(c.end)], target), 1e-3f) << i;
      // The bend plane contains the pole: elbow, shoulder, target and pole are coplanar.
      const glm::vec3 n = glm::cross(pw[static_cast<size_t>(c.mid)] - A, target - A);
      const glm::vec3 pp = pole - A;
      const glm::vec3 u = glm::normalize(target - A);
      if (glm::length(pp - glm::dot(pp, u) * u) > 0.05f && glm::length(n) > 1e-3f)
        ASSERT_LT(std::fabs(glm::dot(glm::normalize(n), glm::normalize(pp))), 2e-3f) << i;
    }
  }
}

TEST(Ik, ElbowStaysOnThePoleSideAndKneesBendForward) {
  const Skeleton s = Skeleton::mannequin();
  Pose p = Pose::rest(s);
  const auto w = forwardKinematics(s, p);
  const glm::vec3 hip = w[static_cast<size_t>(s.joint(Role::LeftThigh))].translation;
  // Foot raised 30 cm with the knee pole in front: the knee moves forward (+z).
  solveLimb(s, p, Limb::LeftLeg, hip + glm::vec3(0, -0.6f, 0), hip + glm::vec3(0, -0.4f, 1.0f));
  const auto pw = jointPositions(s, p);
  EXPECT_GT(pw[static_cast<size_t>(s.joint(Role::LeftShin))].z, 0.15f);
  // Knee hinge: the shin rotates about x only, positive for a knee bending forward of the line.
  const glm::vec3 ypr = yawPitchRoll(p.rotation[static_cast<size_t>(s.joint(Role::LeftShin))]);
  EXPECT_GT(ypr.y, 10.0f);
}

TEST(Ik, UnreachableTargetsGiveAStraightLimbAndTheFlag) {
  const Skeleton s = Skeleton::mannequin();
  Rng r;
  for (Limb limb : kLimbs) {
    const TwoBoneChain c = limbChain(s, limb);
    const auto w = forwardKinematics(s, Pose::rest(s));
    const glm::vec3 A = w[static_cast<size_t>(c.upper)].translation;
    for (int i = 0; i < 1000; ++i) {
      Pose p = Pose::rest(s);
      const glm::vec3 dir = r.dir();
      const IkResult res = solveLimb(s, p, limb, A + dir * r.uni(1.0f, 10.0f), A + r.dir());
      ASSERT_FALSE(res.reached);
      const auto pw = jointPositions(s, p);
      const glm::vec3 a = pw[static_cast<size_t>(c.mid)] - A, b = pw[static_cast<size_t>(c.end)] - pw[static_cast<size_t>(c.mid)];
      ASSERT_GT(glm::dot(glm::normalize(a), glm::normalize(b)), 0.9999f);   // straight
      ASSERT_GT(glm::dot(glm::normalize(a + b), dir), 0.9999f);             // pointing at the target
    }
  }
}

TEST(Ik, NeverNaNOverAHundredThousandTargetsIncludingDegenerateOnes) {
  const Skeleton s = Skeleton::mannequin();
  Rng r;
  int n = 0;
  Pose p = Pose::rest(s);
  for (int i = 0; i < 25000; ++i) {
    for (Limb limb : kLimbs) {
      const TwoBoneChain c = limbChain(s, limb);
      const auto w = forwardKinematics(s, p);
      const glm::vec3 A = w[static_cast<size_t>(c.upper)].translation;
      glm::vec3 target, pole;
      switch (i % 5) {
        case 0: target = A; pole = A + r.dir(); break;                        // at the shoulder/hip
        case 1: target = A + r.dir() * 0.4f; pole = A + (target - A) * 2.0f; break;  // collinear pole
        case 2: target = A + r.dir() * r.uni(0, 1e-7f); pole = A; break;      // both at the joint
        case 3: target = A + r.dir() * r.uni(0, 3); pole = A + r.dir() * r.uni(0, 1); break;
        default: target = A + glm::vec3(0, -1, 0) * r.uni(0, 1.0f); pole = target; break;  // pole at target
      }
      const IkResult res = solveLimb(s, p, limb, target, pole);
      ++n;
      ASSERT_TRUE(std::isfinite(res.error));
      ASSERT_TRUE(p.finite()) << "case " << i % 5;
    }
  }
  EXPECT_EQ(n, 100000);
}

TEST(Ik, JointLimitsClampTheHead) {
  const Skeleton s = Skeleton::mannequin();
  Pose p = Pose::rest(s);
  p.rotation[static_cast<size_t>(s.joint(Role::Head))] = fromYawPitchRoll(120, 0, 0);
  p.rotation[static_cast<size_t>(s.joint(Role::Neck))] = fromYawPitchRoll(0, -80, 0);
  clampNeckAndHead(s, p);
  const glm::vec3 h = yawPitchRoll(p.rotation[static_cast<size_t>(s.joint(Role::Head))]);
  const glm::vec3 n = yawPitchRoll(p.rotation[static_cast<size_t>(s.joint(Role::Neck))]);
  EXPECT_NEAR(h.x, headLimit().yawDeg, 1e-3f);
  EXPECT_NEAR(n.y, -neckLimit().pitchUpDeg, 1e-3f);
  // Within the limits a rotation is untouched.
  const glm::quat q = fromYawPitchRoll(20, 10, -5);
  EXPECT_NEAR(std::fabs(glm::dot(clampRotation(q, headLimit()), q)), 1.0f, 1e-6f);
}

TEST(Ik, TorsoTwistTurnsTheShouldersAndAimHeadFacesTheTarget) {
  const Skeleton s = Skeleton::mannequin();
  Pose p = Pose::rest(s);
  twistTorso(s, p, 30);
  const auto w = jointPositions(s, p);
  const glm::vec3 sh = w[static_cast<size_t>(s.joint(Role::LeftUpperArm))] - w[static_cast<size_t>(s.joint(Role::RightUpperArm))];
  EXPECT_NEAR(glm::degrees(std::atan2(-sh.z, sh.x)), 30.0f, 0.5f);  // shoulder line yawed 30 degrees left
  Pose q = Pose::rest(s);
  const glm::vec3 target(1.0f, 0.6f, 1.0f);  // 45 degrees to the left, at about eye height
  const float left = aimHead(s, q, target, 0.5f);
  EXPECT_LT(left, 2.0f);
  Pose far = Pose::rest(s);
  EXPECT_GT(aimHead(s, far, glm::vec3(0.0f, 0.6f, -1.0f)), 60.0f);  // behind: limits stop the head
}

TEST(Eyes, LookAtAPointAndStopAtTheLimit) {
  const Skeleton s = Skeleton::mannequin();
  Pose p = Pose::rest(s);
  const RigidTransform root{glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0)), glm::vec3(2, 0.97f, 3)};
  // A point 1 m in front of the eyes (in the world: the actor faces +x).
  const auto w = forwardKinematics(s, p, root);
  const glm::vec3 mid = 0.5f * (w[5].translation + w[6].translation);
  const glm::vec3 target = mid + glm::vec3(1.0f, -0.1f, 0.2f);
  const EyeAim a = aimEyes(s, p, target, FixationSpace::World, root);
  EXPECT_FALSE(a.clamped[0]);
  EXPECT_FALSE(a.clamped[1]);
  const auto w2 = forwardKinematics(s, p, root);
  for (int e : {5, 6}) {
    const glm::vec3 gaze = w2[static_cast<size_t>(e)].rotation * glm::vec3(0, 0, 1);
    EXPECT_GT(glm::dot(gaze, glm::normalize(target - w2[static_cast<size_t>(e)].translation)), 0.99999f);
  }
  // The eyes converge: the left eye turns right (negative yaw), the right eye left.
  EXPECT_LT(a.yawPitchDeg[0].x, a.yawPitchDeg[1].x);
  // Far to the side in head coordinates: clamped at the yaw limit.
  const EyeAim b = aimEyes(s, p, glm::vec3(5, 0.07f, 0.1f), FixationSpace::Head);
  EXPECT_TRUE(b.clamped[0] && b.clamped[1]);
  EXPECT_NEAR(b.yawPitchDeg[0].x, EyeLimits{}.yawDeg, 1e-4f);
  // Straight below: clamped at the down limit.
  const EyeAim c = aimEyes(s, p, glm::vec3(0, -3, 0.5f), FixationSpace::Head);
  EXPECT_NEAR(c.yawPitchDeg[0].y, EyeLimits{}.pitchDownDeg, 1e-4f);
}
