#include "mannequin/body_mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>

#include <glm/gtx/quaternion.hpp>

#include "comms/error.h"

namespace gp {

namespace {

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;

// A closed capsule (a sphere when a == b) from a to b with radius r, as an OpenMesh triangle mesh.
Mesh capsule(glm::vec3 a, glm::vec3 b, float r, int seg, glm::vec3 squash = glm::vec3(1.0f)) {
  Mesh m;
  const glm::vec3 d = b - a;
  const float len = glm::length(d);
  const glm::quat q = len > 1e-9f ? glm::rotation(glm::vec3(0, 1, 0), d / len) : glm::quat(1, 0, 0, 0);
  const int rings = std::max(2, seg / 4);  // per hemisphere
  std::vector<std::vector<Mesh::VertexHandle>> grid;
  auto put = [&](glm::vec3 p) {
    const glm::vec3 w = a + q * (p * squash);
    return m.add_vertex(Mesh::Point(w.x, w.y, w.z));
  };
  const auto bottom = put(glm::vec3(0, -r, 0));
  for (int h = 0; h < 2; ++h) {
    for (int i = 1; i <= rings; ++i) {
      // Bottom hemisphere rings from the pole up; then the top hemisphere from its equator up.
      const float t = h == 0 ? static_cast<float>(i) / rings : static_cast<float>(i - 1) / rings;
      const float phi = h == 0 ? -glm::half_pi<float>() + t * glm::half_pi<float>() : t * glm::half_pi<float>();
      if (h == 1 && i == 1 && len < 1e-9f) continue;  // sphere: the equator ring is shared
      const float y = r * std::sin(phi) + (h == 1 ? len : 0.0f);
      const float rr = r * std::cos(phi);
      std::vector<Mesh::VertexHandle> ring;
      for (int k = 0; k < seg; ++k) {
        const float th = glm::two_pi<float>() * static_cast<float>(k) / seg;
        ring.push_back(put(glm::vec3(rr * std::cos(th), y, -rr * std::sin(th))));
      }
      grid.push_back(ring);
    }
  }
  const auto top = put(glm::vec3(0, r + len, 0));
  for (int k = 0; k < seg; ++k) m.add_face(bottom, grid.front()[static_cast<size_t>((k + 1) % seg)], grid.front()[static_cast<size_t>(k)]);
  for (size_t i = 0; i + 1 < grid.size(); ++i)
    for (int k = 0; k < seg; ++k) {
      const auto a0 = grid[i][static_cast<size_t>(k)], a1 = grid[i][static_cast<size_t>((k + 1) % seg)];
      const auto b0 = grid[i + 1][static_cast<size_t>(k)], b1 = grid[i + 1][static_cast<size_t>((k + 1) % seg)];
      m.add_face(a0, a1, b1);
      m.add_face(a0, b1, b0);
    }
  for (int k = 0; k < seg; ++k) m.add_face(top, grid.back()[static_cast<size_t>(k)], grid.back()[static_cast<size_t>((k + 1) % seg)]);
  return m;
}

void append(BodyPart& part, Mesh& m) {
  m.request_face_normals();
  m.request_vertex_normals();
  m.update_normals();
  const uint32_t base = static_cast<uint32_t>(part.positions.size());
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    const auto n = m.normal(v);
    part.positions.emplace_back(p[0], p[1], p[2]);
    part.normals.push_back(glm::normalize(glm::vec3(n[0], n[1], n[2])));
  }
  for (auto f : m.faces())
    for (auto v : m.fv_range(f)) part.indices.push_back(base + static_cast<uint32_t>(v.idx()));
}

}  // namespace

std::vector<BodyPart> buildBodyMesh(const Skeleton& s, const BodyColours& c, int segments) {
  segments = std::clamp(segments, 8, 64);
  const float leg = s.legLength();
  if (!(leg > 0)) throw Error("buildBodyMesh: the skeleton has no legs (needs a mannequin skeleton)");
  const float k = leg / 0.86f;  // radii scale with the figure
  const auto rest = forwardKinematics(s, Pose::rest(s));
  std::vector<BodyPart> parts;
  auto part = [&](const std::string& name, Role role, glm::vec3 colour) -> BodyPart* {
    const int j = s.joint(role);
    if (j < 0) return nullptr;
    BodyPart p;
    p.name = name;
    p.joint = j;
    p.colour = colour;
    p.bind = rest[static_cast<size_t>(j)].matrix();
    parts.push_back(std::move(p));
    return &parts.back();
  };
  auto off = [&](Role child) { return s.joint(child) >= 0 ? s[s.joint(child)].offset : glm::vec3(0.0f); };
  auto add = [&](BodyPart* p, glm::vec3 a, glm::vec3 b, float r, glm::vec3 squash = glm::vec3(1.0f)) {
    if (!p) return;
    Mesh m = capsule(a, b, r * k, segments, squash);
    append(*p, m);
  };
  const glm::vec3 v0(0.0f);
  add(part("pelvis", Role::Pelvis, c.trousers), glm::vec3(-0.07f, -0.02f, 0) * k, glm::vec3(0.07f, -0.02f, 0) * k, 0.10f, glm::vec3(1, 1, 0.8f));
  add(part("spine", Role::Spine, c.shirt), v0, off(Role::Chest), 0.105f, glm::vec3(1, 1, 0.75f));
  add(part("chest", Role::Chest, c.shirt), glm::vec3(-0.08f, 0.10f, 0) * k, glm::vec3(0.08f, 0.10f, 0) * k, 0.11f, glm::vec3(1, 1, 0.75f));
  add(part("neck", Role::Neck, c.skin), v0, off(Role::Head), 0.045f);
  // The head sits back from the eye joints so the eyes stand proud of the face (visible in close-ups).
  add(part("head", Role::Head, c.skin), glm::vec3(0, 0.085f, -0.01f) * k, glm::vec3(0, 0.085f, -0.01f) * k, 0.10f, glm::vec3(0.85f, 1.05f, 0.9f));
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "left_" : "right_";
    const Role eye = side == 0 ? Role::LeftEye : Role::RightEye;
    // Sclera: a white ball at the eye joint; iris: a dark ball set forward so a disc of it shows
    // through the front of the sclera and turns with the eye.
    add(part(p + "eye_sclera", eye, c.sclera), v0, v0, 0.012f);
    add(part(p + "eye_iris", eye, c.iris), glm::vec3(0, 0, 0.0075f) * k, glm::vec3(0, 0, 0.0075f) * k, 0.0065f);
    const Role clav = side == 0 ? Role::LeftClavicle : Role::RightClavicle, up = side == 0 ? Role::LeftUpperArm : Role::RightUpperArm,
               fo = side == 0 ? Role::LeftForearm : Role::RightForearm, ha = side == 0 ? Role::LeftHand : Role::RightHand,
               th = side == 0 ? Role::LeftThigh : Role::RightThigh, sh = side == 0 ? Role::LeftShin : Role::RightShin,
               ft = side == 0 ? Role::LeftFoot : Role::RightFoot, to = side == 0 ? Role::LeftToe : Role::RightToe;
    add(part(p + "clavicle", clav, c.shirt), v0, off(up), 0.05f);
    add(part(p + "upper_arm", up, c.shirt), v0, off(fo), 0.045f);
    add(part(p + "forearm", fo, c.skin), v0, off(ha), 0.037f);
    add(part(p + "hand", ha, c.skin), v0, glm::vec3(0, -0.15f, 0) * k, 0.035f, glm::vec3(1.0f, 1.0f, 0.5f));
    add(part(p + "thigh", th, c.trousers), v0, off(sh), 0.07f);
    add(part(p + "shin", sh, c.trousers), v0, off(ft), 0.05f);
    add(part(p + "foot", ft, c.shoes), glm::vec3(0, -0.03f, -0.03f) * k, off(to) + glm::vec3(0, 0.005f, 0) * k, 0.04f, glm::vec3(0.9f, 0.7f, 1.0f));
    add(part(p + "toe", to, c.shoes), v0, glm::vec3(0, 0, 0.045f) * k, 0.03f, glm::vec3(1.0f, 0.6f, 1.0f));
  }
  return parts;
}

}  // namespace gp
