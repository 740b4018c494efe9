#include "world/mesh.h"

// OpenMesh: the IO header must come before the kernel header.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "comms/error.h"

namespace gp {
namespace {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
constexpr size_t kMaxMeshBytes = size_t{256} << 20;  // refuse mesh files over 256 MiB
constexpr size_t kMaxTriangles = 20'000'000;

// Flattens an OpenMesh mesh and moves it so the bottom centre of its bounding box is the origin.
MeshPtr flatten(TriMesh& m, const std::string& what) {
  if (m.n_faces() == 0) throw Error(what + ": the mesh has no triangles");
  m.request_face_normals();
  m.request_vertex_normals();
  m.update_normals();
  auto out = std::make_shared<MeshData>();
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (auto vh : m.vertices()) {
    const auto& p = m.point(vh);
    const glm::vec3 v(p[0], p[1], p[2]);
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      throw Error(what + ": vertex " + std::to_string(vh.idx()) + " is not a finite point");
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  const glm::vec3 base((lo.x + hi.x) / 2, lo.y, (lo.z + hi.z) / 2);
  out->positions.reserve(m.n_vertices());
  out->normals.reserve(m.n_vertices());
  for (auto vh : m.vertices()) {
    const auto& p = m.point(vh);
    const auto& n = m.normal(vh);
    out->positions.emplace_back(glm::vec3(p[0], p[1], p[2]) - base);
    glm::vec3 nn(n[0], n[1], n[2]);
    const float len = glm::length(nn);
    out->normals.push_back(len > 1e-12f && std::isfinite(len) ? nn / len : glm::vec3(0, 1, 0));
  }
  out->indices.reserve(m.n_faces() * 3);
  for (auto fh : m.faces())
    for (auto vh : m.fv_range(fh)) out->indices.push_back(static_cast<uint32_t>(vh.idx()));
  out->bboxMin = lo - base;
  out->bboxMax = hi - base;
  return out;
}

void addQuad(TriMesh& m, TriMesh::VertexHandle a, TriMesh::VertexHandle b, TriMesh::VertexHandle c,
             TriMesh::VertexHandle d) {
  m.add_face(a, b, c);
  m.add_face(a, c, d);
}

void checkSize(float v, const char* what) {
  if (!(v > 0) || !std::isfinite(v)) throw Error(std::string("mesh: ") + what + " must be a positive number, got " + std::to_string(v));
}

}  // namespace

MeshPtr makeBox(const glm::vec3& s) {
  checkSize(s.x, "box width");
  checkSize(s.y, "box height");
  checkSize(s.z, "box depth");
  TriMesh m;
  // Separate vertices per face so normals stay flat.
  const glm::vec3 h(s.x / 2, s.y, s.z / 2);
  auto V = [&](float x, float y, float z) { return m.add_vertex(TriMesh::Point(x, y, z)); };
  struct Face { glm::vec3 o, u, v; };
  const Face faces[6] = {
      {{-h.x, 0, h.z}, {s.x, 0, 0}, {0, s.y, 0}},     // +z
      {{h.x, 0, -h.z}, {-s.x, 0, 0}, {0, s.y, 0}},    // -z
      {{h.x, 0, h.z}, {0, 0, -s.z}, {0, s.y, 0}},     // +x
      {{-h.x, 0, -h.z}, {0, 0, s.z}, {0, s.y, 0}},    // -x
      {{-h.x, s.y, h.z}, {s.x, 0, 0}, {0, 0, -s.z}},  // +y
      {{-h.x, 0, -h.z}, {s.x, 0, 0}, {0, 0, s.z}},    // -y
  };
  for (const Face& f : faces) {
    const glm::vec3 a = f.o, b = f.o + f.u, c = f.o + f.u + f.v, d = f.o + f.v;
    addQuad(m, V(a.x, a.y, a.z), V(b.x, b.y, b.z), V(c.x, c.y, c.z), V(d.x, d.y, d.z));
  }
  return flatten(m, "box");
}

MeshPtr makeCylinder(float r, float height, int segments) {
  checkSize(r, "cylinder radius");
  checkSize(height, "cylinder height");
  segments = std::max(segments, 6);
  TriMesh m;
  std::vector<TriMesh::VertexHandle> bot, top, sideB, sideT;
  for (int i = 0; i < segments; ++i) {
    const float a = 6.2831853f * i / segments;
    const float x = r * std::sin(a), z = r * std::cos(a);
    bot.push_back(m.add_vertex({x, 0, z}));
    top.push_back(m.add_vertex({x, height, z}));
    sideB.push_back(m.add_vertex({x, 0, z}));
    sideT.push_back(m.add_vertex({x, height, z}));
  }
  const auto cb = m.add_vertex({0, 0, 0}), ct = m.add_vertex({0, height, 0});
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    addQuad(m, sideB[i], sideB[j], sideT[j], sideT[i]);
    m.add_face(ct, top[i], top[j]);
    m.add_face(cb, bot[j], bot[i]);
  }
  return flatten(m, "cylinder");
}

MeshPtr makeSphere(float r, int rings, int segments) {
  checkSize(r, "sphere radius");
  rings = std::max(rings, 4);
  segments = std::max(segments, 6);
  TriMesh m;
  std::vector<std::vector<TriMesh::VertexHandle>> grid;
  const auto south = m.add_vertex({0, 0, 0}), north = m.add_vertex({0, 2 * r, 0});
  for (int i = 1; i < rings; ++i) {
    const float phi = 3.14159265f * i / rings;  // from the south pole
    std::vector<TriMesh::VertexHandle> ring;
    for (int j = 0; j < segments; ++j) {
      const float th = 6.2831853f * j / segments;
      ring.push_back(m.add_vertex({r * std::sin(phi) * std::sin(th), r - r * std::cos(phi), r * std::sin(phi) * std::cos(th)}));
    }
    grid.push_back(ring);
  }
  for (int j = 0; j < segments; ++j) {
    const int k = (j + 1) % segments;
    m.add_face(south, grid.front()[k], grid.front()[j]);
    m.add_face(north, grid.back()[j], grid.back()[k]);
    for (size_t i = 0; i + 1 < grid.size(); ++i) addQuad(m, grid[i][j], grid[i][k], grid[i + 1][k], grid[i + 1][j]);
  }
  return flatten(m, "sphere");
}

namespace {

MeshPtr loadGltf(const std::string& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path) : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) throw Error(path + ": cannot read glTF: " + (err.empty() ? "unknown error" : err));
  TriMesh m;
  for (const auto& mesh : model.meshes) {
    for (const auto& prim : mesh.primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end()) continue;
      const auto& acc = model.accessors.at(it->second);
      if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.bufferView < 0)
        throw Error(path + ": mesh '" + mesh.name + "': POSITION must be float VEC3");
      const auto& view = model.bufferViews.at(acc.bufferView);
      const auto& buf = model.buffers.at(view.buffer);
      const size_t stride = view.byteStride ? view.byteStride : 12;
      if (view.byteOffset + acc.byteOffset + (acc.count ? (acc.count - 1) * stride + 12 : 0) > buf.data.size())
        throw Error(path + ": mesh '" + mesh.name + "': POSITION accessor runs past its buffer");
      std::vector<TriMesh::VertexHandle> vh;
      for (size_t i = 0; i < acc.count; ++i) {
        float p[3];
        std::memcpy(p, buf.data.data() + view.byteOffset + acc.byteOffset + i * stride, 12);
        vh.push_back(m.add_vertex({p[0], p[1], p[2]}));
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        const auto& ia = model.accessors.at(prim.indices);
        const auto& iv = model.bufferViews.at(ia.bufferView);
        const auto& ib = model.buffers.at(iv.buffer);
        const size_t cs = tinygltf::GetComponentSizeInBytes(ia.componentType);
        if (iv.byteOffset + ia.byteOffset + ia.count * cs > ib.data.size())
          throw Error(path + ": mesh '" + mesh.name + "': index accessor runs past its buffer");
        for (size_t i = 0; i < ia.count; ++i) {
          const uint8_t* p = ib.data.data() + iv.byteOffset + ia.byteOffset + i * cs;
          uint32_t v = cs == 1 ? *p : cs == 2 ? *reinterpret_cast<const uint16_t*>(p) : *reinterpret_cast<const uint32_t*>(p);
          if (v >= vh.size()) throw Error(path + ": mesh '" + mesh.name + "': index " + std::to_string(v) + " out of range");
          idx.push_back(v);
        }
      } else {
        for (size_t i = 0; i < vh.size(); ++i) idx.push_back(static_cast<uint32_t>(i));
      }
      for (size_t i = 0; i + 2 < idx.size(); i += 3) m.add_face(vh[idx[i]], vh[idx[i + 1]], vh[idx[i + 2]]);
    }
  }
  return flatten(m, path);
}

}  // namespace

MeshPtr loadMesh(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": mesh file not found");
  const auto size = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read the mesh file: " + ec.message());
  if (size > kMaxMeshBytes) throw Error(path + ": mesh file is larger than the limit of 256 MiB");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".gltf" || ext == ".glb") return loadGltf(path);
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    throw Error(path + ": unknown mesh format '" + ext + "' (use .obj, .off, .ply, .gltf or .glb)");
  TriMesh m;
  OpenMesh::IO::Options opt;
  omlog().disable();
  omerr().disable();
  if (!OpenMesh::IO::read_mesh(m, path, opt)) throw Error(path + ": the mesh file cannot be read as " + ext.substr(1));
  if (m.n_faces() > kMaxTriangles) throw Error(path + ": more than 20,000,000 triangles");
  return flatten(m, path);
}

}  // namespace gp
