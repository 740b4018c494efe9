#include "mannequin/ik.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

namespace {

float safeLen(const glm::vec3& v) { return std::sqrt(glm::dot(v, v)); }

glm::vec3 anyPerpendicular(const glm::vec3& u) {
  const glm::vec3 ax = std::fabs(u.x) < 0.6f ? glm::vec3(1, 0, 0) : (std::fabs(u.y) < 0.6f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
  return glm::normalize(ax - glm::dot(ax, u) * u);
}

// Component of v perpendicular to unit u, normalised; nullopt when too small.
std::optional<glm::vec3> perpendicular(const glm::vec3& v, const glm::vec3& u, float minLen) {
  const glm::vec3 p = v - glm::dot(v, u) * u;
  const float l = safeLen(p);
  if (!(l > minLen)) return std::nullopt;
  return p / l;
}

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

TwoBoneChain limbChain(const Skeleton& s, Limb limb) {
  TwoBoneChain c;
  Role r[3];
  switch (limb) {
    case Limb::LeftArm: r[0] = Role::LeftUpperArm, r[1] = Role::LeftForearm, r[2] = Role::LeftHand; break;
    case Limb::RightArm: r[0] = Role::RightUpperArm, r[1] = Role::RightForearm, r[2] = Role::RightHand; break;
    case Limb::LeftLeg: r[0] = Role::LeftThigh, r[1] = Role::LeftShin, r[2] = Role::LeftFoot; break;
    case Limb::RightLeg: r[0] = Role::RightThigh, r[1] = Role::RightShin, r[2] = Role::RightFoot; break;
  }
  c.upper = s.joint(r[0]);
  c.mid = s.joint(r[1]);
  c.end = s.joint(r[2]);
  if (c.upper < 0 || c.mid < 0 || c.end < 0) throw Error(std::string("limbChain: the skeleton lacks the ") + roleName(r[0]) + "/" + roleName(r[1]) + "/" + roleName(r[2]) + " joints");
  if (s[c.mid].parent != c.upper || s[c.end].parent != c.mid) throw Error(std::string("limbChain: ") + roleName(r[0]) + ", " + roleName(r[1]) + ", " + roleName(r[2]) + " are not a parent-child chain");
  const bool arm = limb == Limb::LeftArm || limb == Limb::RightArm;
  c.hinge = glm::vec3(1, 0, 0);
  c.bendSign = arm ? -1.0f : 1.0f;
  c.maxBendDeg = arm ? 150.0f : 150.0f;
  return c;
}

IkResult solveTwoBone(const Skeleton& s, const TwoBoneChain& c, Pose& pose, std::vector<RigidTransform>& world,
                      const glm::vec3& targetIn, const std::optional<glm::vec3>& pole, const std::optional<glm::quat>& endRotation) {
  const size_t up = static_cast<size_t>(c.upper), mi = static_cast<size_t>(c.mid), en = static_cast<size_t>(c.end);
  const int parent = s[c.upper].parent;
  const RigidTransform P = parent >= 0 ? world[static_cast<size_t>(parent)] : RigidTransform{};
  const glm::vec3 A = P.apply(pose.translation[up]);
  const glm::vec3 h = c.hinge;
  // Project the bones onto the hinge plane (the mannequin's already lie in it).
  glm::vec3 o1 = pose.translation[mi] - glm::dot(pose.translation[mi], h) * h;
  glm::vec3 o2 = pose.translation[en] - glm::dot(pose.translation[en], h) * h;
  const float l1 = safeLen(o1), l2 = safeLen(o2);
  const float scale = std::max(l1 + l2, 1e-6f);
  glm::vec3 target = finite3(targetIn) ? targetIn : world[en].translation;

  // Signed rest angle from o1 to o2 about the hinge.
  float phi0 = 0.0f;
  if (l1 > 1e-9f && l2 > 1e-9f) phi0 = std::atan2(glm::dot(glm::cross(o1, o2), h), glm::dot(o1, o2));
  const float maxBend = glm::radians(std::clamp(c.maxBendDeg, 0.0f, 179.0f));
  const float dmax = l1 + l2;
  const float dmin = std::sqrt(std::max(0.0f, l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(maxBend)));

  glm::vec3 d = target - A;
  float dist = safeLen(d);
  bool reached = true;
  float beta;  // angle between o1 and the rotated o2
  if (dist > dmax) {
    beta = 0.0f;
    reached = dist <= dmax * (1 + 1e-6f) + 1e-7f;
  } else if (dist < dmin) {
    beta = maxBend;
    reached = dist >= dmin * (1 - 1e-6f) - 1e-7f;
  } else {
    const float cb = (dist * dist - l1 * l1 - l2 * l2) / std::max(2 * l1 * l2, 1e-12f);
    beta = std::acos(std::clamp(cb, -1.0f, 1.0f));
  }
  const float theta = c.bendSign * beta - phi0;
  const glm::quat qMid = glm::angleAxis(theta, h);
  glm::vec3 E = o1 + qMid * o2;
  float el = safeLen(E);
  glm::vec3 u0 = el > 1e-9f * scale ? E / el : (l1 > 0 ? o1 / l1 : glm::vec3(0, -1, 0));
  if (!finite3(u0) || safeLen(u0) < 0.5f) u0 = glm::vec3(0, -1, 0);
  // Which side of the shoulder-hand line the elbow lies on, from a clearly bent configuration.
  float s0 = 1.0f;
  {
    const glm::quat qb = glm::angleAxis(c.bendSign * glm::radians(60.0f) - phi0, h);
    const glm::vec3 Eb = o1 + qb * o2;
    const float lb = safeLen(Eb);
    if (lb > 1e-9f) {
      const glm::vec3 ub = Eb / lb;
      s0 = glm::dot(o1 - glm::dot(o1, ub) * ub, glm::cross(h, ub)) >= 0 ? 1.0f : -1.0f;
    }
  }
  // Desired direction to the target (fallback: the current direction of the limb).
  glm::vec3 u;
  if (dist > 1e-6f * scale) {
    u = d / dist;
  } else {
    const glm::vec3 cur = world[en].translation - A;
    const float cl = safeLen(cur);
    u = cl > 1e-6f * scale ? cur / cl : glm::normalize(P.rotation * pose.rotation[up] * u0);
  }
  // The hinge direction in the world: from the pole, else from the current hinge.
  const glm::vec3 polePoint = pole && finite3(*pole) ? *pole : world[mi].translation;
  glm::vec3 n;
  if (auto pp = perpendicular(polePoint - A, u, 1e-5f * scale)) {
    n = s0 * glm::normalize(glm::cross(u, *pp));
  } else {
    const glm::vec3 hc = P.rotation * pose.rotation[up] * h;
    if (auto ph = perpendicular(hc, u, 1e-3f)) n = *ph;
    else n = anyPerpendicular(u);
  }
  const glm::quat W = glm::normalize(basisFromAxes(u, n, 0, 1) * glm::conjugate(basisFromAxes(u0, h, 0, 1)));
  pose.rotation[up] = glm::normalize(glm::conjugate(P.rotation) * W);
  pose.rotation[mi] = qMid;
  world[up] = P * RigidTransform{pose.rotation[up], pose.translation[up]};
  world[mi] = world[up] * RigidTransform{pose.rotation[mi], pose.translation[mi]};
  if (endRotation) {
    const glm::quat q = glm::normalize(glm::conjugate(world[mi].rotation) * *endRotation);
    if (std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) pose.rotation[en] = q;
  }
  world[en] = world[mi] * RigidTransform{pose.rotation[en], pose.translation[en]};
  IkResult r;
  r.error = glm::distance(world[en].translation, target);
  // A limb bent along the hinge can reach exactly; tolerance for float arithmetic.
  r.reached = reached && r.error <= 1e-5f * scale + 1e-6f;
  return r;
}

IkResult solveLimb(const Skeleton& s, Pose& pose, Limb limb, const glm::vec3& target, const std::optional<glm::vec3>& pole,
                   const std::optional<glm::quat>& endRotation) {
  const TwoBoneChain c = limbChain(s, limb);
  std::vector<RigidTransform> world;
  forwardKinematics(s, pose, world);
  return solveTwoBone(s, c, pose, world, target, pole, endRotation);
}

JointLimit neckLimit() { return {40.0f, 30.0f, 30.0f, 20.0f}; }
JointLimit headLimit() { return {45.0f, 35.0f, 35.0f, 25.0f}; }

glm::vec3 yawPitchRoll(const glm::quat& q) {
  const glm::mat3 m = glm::mat3_cast(glm::normalize(q));
  // q = Ry(a) Rx(b) Rz(c): M12 = -sin b, M02 = sin a cos b, M22 = cos a cos b, M10 = cos b sin c, M11 = cos b cos c.
  const float m12 = m[2][1], m02 = m[2][0], m22 = m[2][2], m10 = m[0][1], m11 = m[1][1], m20 = m[0][2], m00 = m[0][0];
  const float b = std::asin(std::clamp(-m12, -1.0f, 1.0f));
  float a, c;
  if (std::fabs(m12) < 0.99999f) {
    a = std::atan2(m02, m22);
    c = std::atan2(m10, m11);
  } else {
    a = std::atan2(-m20, m00);
    c = 0;
  }
  return glm::degrees(glm::vec3(a, b, c));
}

glm::quat fromYawPitchRoll(float yawDeg, float pitchDeg, float rollDeg) {
  return glm::angleAxis(glm::radians(yawDeg), glm::vec3(0, 1, 0)) * glm::angleAxis(glm::radians(pitchDeg), glm::vec3(1, 0, 0)) *
         glm::angleAxis(glm::radians(rollDeg), glm::vec3(0, 0, 1));
}

glm::quat clampRotation(const glm::quat& q, const JointLimit& l) {
  const glm::vec3 e = yawPitchRoll(q);
  return fromYawPitchRoll(std::clamp(e.x, -l.yawDeg, l.yawDeg), std::clamp(e.y, -l.pitchUpDeg, l.pitchDownDeg), std::clamp(e.z, -l.rollDeg, l.rollDeg));
}

void clampNeckAndHead(const Skeleton& s, Pose& pose) {
  const int n = s.joint(Role::Neck), h = s.joint(Role::Head);
  if (n >= 0) pose.rotation[static_cast<size_t>(n)] = clampRotation(pose.rotation[static_cast<size_t>(n)], neckLimit());
  if (h >= 0) pose.rotation[static_cast<size_t>(h)] = clampRotation(pose.rotation[static_cast<size_t>(h)], headLimit());
}

void twistTorso(const Skeleton& s, Pose& pose, float yawDeg) {
  if (!std::isfinite(yawDeg)) return;
  yawDeg = std::clamp(yawDeg, -60.0f, 60.0f);
  const int sp = s.joint(Role::Spine), ch = s.joint(Role::Chest);
  if (sp >= 0) pose.rotation[static_cast<size_t>(sp)] = glm::normalize(pose.rotation[static_cast<size_t>(sp)] * glm::angleAxis(glm::radians(0.4f * yawDeg), glm::vec3(0, 1, 0)));
  if (ch >= 0) pose.rotation[static_cast<size_t>(ch)] = glm::normalize(pose.rotation[static_cast<size_t>(ch)] * glm::angleAxis(glm::radians(0.6f * yawDeg), glm::vec3(0, 1, 0)));
}

float aimHead(const Skeleton& s, Pose& pose, const glm::vec3& target, float torsoFraction) {
  const int neck = s.joint(Role::Neck), head = s.joint(Role::Head), pelvis = s.joint(Role::Pelvis);
  if (neck < 0 || head < 0 || !finite3(target)) return 0.0f;
  std::vector<RigidTransform> w;
  forwardKinematics(s, pose, w);
  const size_t hn = static_cast<size_t>(head), nn = static_cast<size_t>(neck);
  torsoFraction = std::clamp(std::isfinite(torsoFraction) ? torsoFraction : 0.0f, 0.0f, 1.0f);
  if (torsoFraction > 0 && pelvis >= 0) {
    const glm::vec3 dp = glm::conjugate(w[static_cast<size_t>(pelvis)].rotation) * (target - w[hn].translation);
    if (dp.x * dp.x + dp.z * dp.z > 1e-10f) {
      twistTorso(s, pose, torsoFraction * glm::degrees(std::atan2(dp.x, dp.z)));
      forwardKinematics(s, pose, w);
    }
  }
  const int chest = s[neck].parent;
  const glm::quat Qc = chest >= 0 ? w[static_cast<size_t>(chest)].rotation : glm::quat(1, 0, 0, 0);
  const glm::vec3 dc = glm::conjugate(Qc) * (target - w[hn].translation);
  const float horiz = std::sqrt(dc.x * dc.x + dc.z * dc.z);
  if (horiz + std::fabs(dc.y) < 1e-6f) return 0.0f;
  const float yaw = glm::degrees(std::atan2(dc.x, dc.z));
  const float pitch = glm::degrees(std::atan2(-dc.y, horiz));
  const JointLimit nl = neckLimit(), hl = headLimit();
  const float ny = std::clamp(0.4f * yaw, -nl.yawDeg, nl.yawDeg);
  const float hy = std::clamp(yaw - ny, -hl.yawDeg, hl.yawDeg);
  const float np = std::clamp(0.4f * pitch, -nl.pitchUpDeg, nl.pitchDownDeg);
  const float hp = std::clamp(pitch - np, -hl.pitchUpDeg, hl.pitchDownDeg);
  pose.rotation[nn] = fromYawPitchRoll(ny, np, 0);
  pose.rotation[hn] = fromYawPitchRoll(hy, hp, 0);
  forwardKinematics(s, pose, w);
  const glm::vec3 fwd = w[hn].rotation * glm::vec3(0, 0, 1);
  const glm::vec3 want = glm::normalize(target - w[hn].translation);
  return glm::degrees(std::acos(std::clamp(glm::dot(fwd, want), -1.0f, 1.0f)));
}

}  // namespace gp
