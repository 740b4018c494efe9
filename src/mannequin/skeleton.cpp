#include "mannequin/skeleton.h"

#include <array>
#include <cassert>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>

#include "comms/error.h"

namespace gp {

namespace {
constexpr std::array<const char*, kRoleCount> kRoleNames = {
    "pelvis", "spine", "chest", "neck", "head", "left_eye", "right_eye",
    "left_clavicle", "left_upper_arm", "left_forearm", "left_hand",
    "right_clavicle", "right_upper_arm", "right_forearm", "right_hand",
    "left_thigh", "left_shin", "left_foot", "left_toe",
    "right_thigh", "right_shin", "right_foot", "right_toe"};

bool finiteVec(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

const char* roleName(Role r) {
  const int i = static_cast<int>(r);
  return i < kRoleCount ? kRoleNames[static_cast<size_t>(i)] : "none";
}

std::optional<Role> roleFromName(std::string_view name) {
  for (int i = 0; i < kRoleCount; ++i)
    if (name == kRoleNames[static_cast<size_t>(i)]) return static_cast<Role>(i);
  return std::nullopt;
}

Role endEffectorRole(EndEffector e) {
  switch (e) {
    case EndEffector::LeftHand: return Role::LeftHand;
    case EndEffector::RightHand: return Role::RightHand;
    case EndEffector::LeftFoot: return Role::LeftFoot;
    case EndEffector::RightFoot: return Role::RightFoot;
    case EndEffector::Head: return Role::Head;
    case EndEffector::Pelvis: return Role::Pelvis;
  }
  return Role::Pelvis;
}

glm::mat4 RigidTransform::matrix() const {
  glm::mat4 m = glm::mat4_cast(rotation);
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

RigidTransform RigidTransform::fromMatrix(const glm::mat4& m) {
  glm::mat3 r(m);
  for (int c = 0; c < 3; ++c) {
    const float len = glm::length(r[c]);
    if (len > 0) r[c] /= len;
  }
  return {glm::normalize(glm::quat_cast(r)), glm::vec3(m[3])};
}

int Skeleton::add(std::string name, int parent, glm::vec3 offset, Role role) {
  assert((joints_.empty() && parent == -1) || (parent >= 0 && parent < size()));
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = offset;
  joints_.push_back(std::move(j));
  if (role != Role::None) setRole(size() - 1, role);
  return size() - 1;
}

int Skeleton::find(std::string_view name) const {
  for (int i = 0; i < size(); ++i)
    if (joints_[static_cast<size_t>(i)].name == name) return i;
  return -1;
}

int Skeleton::joint(Role r) const {
  for (int i = 0; i < size(); ++i)
    if (joints_[static_cast<size_t>(i)].role == r) return i;
  return -1;
}

void Skeleton::setRole(int joint, Role r) {
  if (r != Role::None)
    for (auto& j : joints_)
      if (j.role == r) j.role = Role::None;
  joints_[static_cast<size_t>(joint)].role = r;
}

std::vector<int> Skeleton::children(int joint) const {
  std::vector<int> c;
  for (int i = 0; i < size(); ++i)
    if (joints_[static_cast<size_t>(i)].parent == joint) c.push_back(i);
  return c;
}

MannequinDims MannequinDims::forHeight(float height) {
  MannequinDims d;
  const float k = height / 1.75f;
  d.height = height;
  d.hipHeight *= k;
  d.ankleHeight *= k;
  d.toeHeight *= k;
  return d;
}

Skeleton Skeleton::mannequin(float height) {
  if (!(height >= 1.0f && height <= 2.5f)) throw Error("mannequin: height " + std::to_string(height) + " m is outside 1.0..2.5");
  const float k = height / 1.75f;
  auto v = [k](float x, float y, float z) { return glm::vec3(x, y, z) * k; };
  Skeleton s;
  // Adult proportions for 1.75 m: hip joints 0.93 m, shoulders 1.44 m, eyes 1.66 m above the soles.
  s.add("pelvis", -1, v(0, 0, 0), Role::Pelvis);
  s.add("spine", 0, v(0, 0.10f, -0.01f), Role::Spine);
  s.add("chest", 1, v(0, 0.20f, 0.0f), Role::Chest);
  s.add("neck", 2, v(0, 0.22f, 0.0f), Role::Neck);
  s.add("head", 3, v(0, 0.10f, 0.02f), Role::Head);
  s.add("left_eye", 4, v(0.032f, 0.07f, 0.085f), Role::LeftEye);
  s.add("right_eye", 4, v(-0.032f, 0.07f, 0.085f), Role::RightEye);
  for (int side = 0; side < 2; ++side) {
    const float sx = side == 0 ? 1.0f : -1.0f;
    const std::string p = side == 0 ? "left_" : "right_";
    const int c = s.add(p + "clavicle", 2, v(0.02f * sx, 0.17f, 0.0f), side == 0 ? Role::LeftClavicle : Role::RightClavicle);
    const int u = s.add(p + "upper_arm", c, v(0.16f * sx, 0.0f, 0.0f), side == 0 ? Role::LeftUpperArm : Role::RightUpperArm);
    const int f = s.add(p + "forearm", u, v(0, -0.29f, 0), side == 0 ? Role::LeftForearm : Role::RightForearm);
    const int h = s.add(p + "hand", f, v(0, -0.26f, 0), side == 0 ? Role::LeftHand : Role::RightHand);
    s.joints_[static_cast<size_t>(h)].hasEndSite = true;
    s.joints_[static_cast<size_t>(h)].endSite = v(0, -0.18f, 0);
  }
  for (int side = 0; side < 2; ++side) {
    const float sx = side == 0 ? 1.0f : -1.0f;
    const std::string p = side == 0 ? "left_" : "right_";
    const int t = s.add(p + "thigh", 0, v(0.09f * sx, -0.04f, 0), side == 0 ? Role::LeftThigh : Role::RightThigh);
    const int sh = s.add(p + "shin", t, v(0, -0.43f, 0), side == 0 ? Role::LeftShin : Role::RightShin);
    const int ft = s.add(p + "foot", sh, v(0, -0.43f, 0), side == 0 ? Role::LeftFoot : Role::RightFoot);
    const int to = s.add(p + "toe", ft, v(0, -0.05f, 0.14f), side == 0 ? Role::LeftToe : Role::RightToe);
    s.joints_[static_cast<size_t>(to)].hasEndSite = true;
    s.joints_[static_cast<size_t>(to)].endSite = v(0, 0, 0.06f);
  }
  s.joints_[4].hasEndSite = true;
  s.joints_[4].endSite = v(0, 0.16f, 0);
  s.joints_[5].hasEndSite = true;
  s.joints_[5].endSite = v(0, 0, 0.012f);
  s.joints_[6].hasEndSite = true;
  s.joints_[6].endSite = v(0, 0, 0.012f);
  return s;
}

float Skeleton::legLength() const {
  for (auto [t, sh, f] : {std::array<Role, 3>{Role::LeftThigh, Role::LeftShin, Role::LeftFoot},
                          std::array<Role, 3>{Role::RightThigh, Role::RightShin, Role::RightFoot}}) {
    const int a = joint(t), b = joint(sh), c = joint(f);
    if (a < 0 || b < 0 || c < 0) continue;
    const Pose p = Pose::rest(*this);
    const auto pos = jointPositions(*this, p);
    return glm::distance(pos[static_cast<size_t>(a)], pos[static_cast<size_t>(b)]) +
           glm::distance(pos[static_cast<size_t>(b)], pos[static_cast<size_t>(c)]);
  }
  return 0.0f;
}

Pose Pose::rest(const Skeleton& s) {
  Pose p;
  p.translation.reserve(static_cast<size_t>(s.size()));
  for (const auto& j : s.joints()) p.translation.push_back(j.offset);
  p.rotation.assign(static_cast<size_t>(s.size()), glm::quat(1, 0, 0, 0));
  return p;
}

bool Pose::finite() const {
  for (const auto& t : translation)
    if (!finiteVec(t)) return false;
  for (const auto& q : rotation)
    if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
  return true;
}

void forwardKinematics(const Skeleton& s, const Pose& p, std::vector<RigidTransform>& out, const RigidTransform& root) {
  const auto& js = s.joints();
  out.resize(js.size());
  for (size_t i = 0; i < js.size(); ++i) {
    const RigidTransform local{p.rotation[i], p.translation[i]};
    out[i] = js[i].parent < 0 ? root * local : out[static_cast<size_t>(js[i].parent)] * local;
  }
}

std::vector<RigidTransform> forwardKinematics(const Skeleton& s, const Pose& p, const RigidTransform& root) {
  std::vector<RigidTransform> out;
  forwardKinematics(s, p, out, root);
  return out;
}

std::vector<glm::vec3> jointPositions(const Skeleton& s, const Pose& p, const RigidTransform& root) {
  std::vector<RigidTransform> w;
  forwardKinematics(s, p, w, root);
  std::vector<glm::vec3> out(w.size());
  for (size_t i = 0; i < w.size(); ++i) out[i] = w[i].translation;
  return out;
}

glm::quat basisFromAxes(glm::vec3 primary, glm::vec3 secondary, int primaryAxis, int secondaryAxis) {
  assert(primaryAxis != secondaryAxis && primaryAxis >= 0 && primaryAxis < 3 && secondaryAxis >= 0 && secondaryAxis < 3);
  float pl = glm::length(primary);
  glm::vec3 a = pl > 1e-12f ? primary / pl : glm::vec3(0, 1, 0);
  glm::vec3 b = secondary - glm::dot(secondary, a) * a;
  float bl = glm::length(b);
  if (bl < 1e-6f) {
    // Any perpendicular: the world axis least aligned with a.
    const glm::vec3 ax = std::fabs(a.x) < 0.6f ? glm::vec3(1, 0, 0) : (std::fabs(a.y) < 0.6f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
    b = ax - glm::dot(ax, a) * a;
    bl = glm::length(b);
  }
  b /= bl;
  glm::mat3 m(0.0f);
  m[primaryAxis] = a;
  m[secondaryAxis] = b;
  const int third = 3 - primaryAxis - secondaryAxis;
  // Right-handed: x = y cross z, y = z cross x, z = x cross y.
  m[third] = glm::cross(m[(third + 1) % 3], m[(third + 2) % 3]);
  return glm::normalize(glm::quat_cast(m));
}

glm::quat alignFrames(glm::vec3 from0, glm::vec3 from1, glm::vec3 to0, glm::vec3 to1) {
  const auto perp = [](glm::vec3 a, glm::vec3 b) {
    const float la = glm::length(a);
    if (la < 1e-12f) return 0.0f;
    a /= la;
    return glm::length(b - glm::dot(a, b) * a);
  };
  if (perp(from0, from1) < 1e-6f || perp(to0, to1) < 1e-6f) {
    if (glm::length(from0) < 1e-12f || glm::length(to0) < 1e-12f) return glm::quat(1, 0, 0, 0);
    return glm::normalize(glm::rotation(glm::normalize(from0), glm::normalize(to0)));
  }
  const glm::quat a = basisFromAxes(from0, from1, 0, 1);
  const glm::quat b = basisFromAxes(to0, to1, 0, 1);
  return glm::normalize(b * glm::conjugate(a));
}

}  // namespace gp
