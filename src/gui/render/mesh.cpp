#include "gui/render/mesh.h"

#include <atomic>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "comms/error.h"

namespace gp::render {

namespace {
std::atomic<uint64_t> g_nextMeshId{1};

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

Mesh::Mesh(MeshData data, std::string name) : data_(std::move(data)), name_(std::move(name)), id_(g_nextMeshId++) {
  auto& d = data_;
  if (d.indices.size() % 3 != 0)
    throw Error("mesh '" + name_ + "': index count " + std::to_string(d.indices.size()) + " is not a multiple of 3");
  if (!d.normals.empty() && d.normals.size() != d.positions.size())
    throw Error("mesh '" + name_ + "': " + std::to_string(d.normals.size()) + " normals for " +
                std::to_string(d.positions.size()) + " positions");
  for (size_t i = 0; i < d.indices.size(); ++i)
    if (d.indices[i] >= d.positions.size())
      throw Error("mesh '" + name_ + "': indices[" + std::to_string(i) + "] = " + std::to_string(d.indices[i]) +
                  " is beyond the " + std::to_string(d.positions.size()) + " positions");
  for (size_t i = 0; i < d.positions.size(); ++i)
    if (!finite(d.positions[i])) throw Error("mesh '" + name_ + "': positions[" + std::to_string(i) + "] is not finite");
  if (d.normals.empty()) {
    d.normals.assign(d.positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < d.indices.size(); t += 3) {
      const uint32_t a = d.indices[t], b = d.indices[t + 1], c = d.indices[t + 2];
      const glm::vec3 n = glm::cross(d.positions[b] - d.positions[a], d.positions[c] - d.positions[a]);
      d.normals[a] += n;
      d.normals[b] += n;
      d.normals[c] += n;
    }
  }
  for (auto& n : d.normals) {
    const float len = glm::length(n);
    n = (len > 1e-12f && std::isfinite(len)) ? n / len : glm::vec3(0, 1, 0);
  }
  if (!d.positions.empty()) {
    min_ = max_ = d.positions[0];
    for (const auto& p : d.positions) {
      min_ = glm::min(min_, p);
      max_ = glm::max(max_, p);
    }
  }
}

MeshPtr makeBox(glm::vec3 h) {
  MeshData d;
  // One quad per face with its own normal so the edges stay sharp.
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      const glm::vec3 n = axes[a] * float(s);
      const glm::vec3 u = axes[(a + 1) % 3] * float(s);
      const glm::vec3 v = axes[(a + 2) % 3];
      const auto base = uint32_t(d.positions.size());
      for (int k = 0; k < 4; ++k) {
        const float su = (k == 1 || k == 2) ? 1.0f : -1.0f;
        const float sv = (k >= 2) ? 1.0f : -1.0f;
        d.positions.push_back((n + u * su + v * sv) * h);
        d.normals.push_back(n);
      }
      d.indices.insert(d.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return std::make_shared<Mesh>(std::move(d), "box");
}

MeshPtr makeSphere(float r, int slices, int stacks) {
  if (slices < 3 || stacks < 2) throw Error("makeSphere: need slices >= 3 and stacks >= 2");
  MeshData d;
  for (int i = 0; i <= stacks; ++i) {
    const float phi = glm::pi<float>() * float(i) / float(stacks);
    for (int j = 0; j <= slices; ++j) {
      const float th = glm::two_pi<float>() * float(j) / float(slices);
      const glm::vec3 n(std::sin(phi) * std::sin(th), std::cos(phi), std::sin(phi) * std::cos(th));
      d.positions.push_back(n * r);
      d.normals.push_back(n);
    }
  }
  const auto row = uint32_t(slices + 1);
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = uint32_t(i) * row + uint32_t(j), b = a + row;
      // The first and last rings meet at a pole: skip the triangle that would have no area.
      if (i > 0) d.indices.insert(d.indices.end(), {a, b, a + 1});
      if (i < stacks - 1) d.indices.insert(d.indices.end(), {a + 1, b, b + 1});
    }
  return std::make_shared<Mesh>(std::move(d), "sphere");
}

MeshPtr makeCylinder(float r, float height, int slices) {
  if (slices < 3) throw Error("makeCylinder: need slices >= 3");
  MeshData d;
  for (int j = 0; j <= slices; ++j) {  // side, smooth
    const float th = glm::two_pi<float>() * float(j) / float(slices);
    const glm::vec3 n(std::sin(th), 0, std::cos(th));
    d.positions.push_back(n * r);
    d.normals.push_back(n);
    d.positions.push_back(n * r + glm::vec3(0, height, 0));
    d.normals.push_back(n);
  }
  for (int j = 0; j < slices; ++j) {
    const auto a = uint32_t(2 * j);
    d.indices.insert(d.indices.end(), {a, a + 2, a + 1, a + 1, a + 2, a + 3});
  }
  for (int cap = 0; cap < 2; ++cap) {  // caps, flat
    const float y = cap ? height : 0.0f;
    const glm::vec3 n(0, cap ? 1.0f : -1.0f, 0);
    const auto centre = uint32_t(d.positions.size());
    d.positions.push_back({0, y, 0});
    d.normals.push_back(n);
    for (int j = 0; j <= slices; ++j) {
      const float th = glm::two_pi<float>() * float(j) / float(slices);
      d.positions.push_back({std::sin(th) * r, y, std::cos(th) * r});
      d.normals.push_back(n);
    }
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = centre + 1 + uint32_t(j);
      if (cap)
        d.indices.insert(d.indices.end(), {centre, a, a + 1});
      else
        d.indices.insert(d.indices.end(), {centre, a + 1, a});
    }
  }
  return std::make_shared<Mesh>(std::move(d), "cylinder");
}

}  // namespace gp::render
