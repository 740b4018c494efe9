#include "world/mesh.h"

// OpenMesh: the IO header must come before the kernel header.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "comms/error.h"

namespace gp {
namespace {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;
constexpr size_t kMaxMeshBytes = size_t{256} << 20;  // refuse mesh files over 256 MiB
constexpr size_t kMaxTriangles = 20'000'000;

// Flattens an OpenMesh mesh and moves it so the bottom centre of its bounding box is the origin.
constexpr float kMaxCoordinate = 1e9f;  // m: a vertex coordinate beyond this is refused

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
    // Centring subtracts the box's middle: coordinates near float's range overflowed to infinity
    // (a binary PLY from CI's fuzzing, session 9). No scene object is a million kilometres away.
    if (std::fabs(v.x) > kMaxCoordinate || std::fabs(v.y) > kMaxCoordinate || std::fabs(v.z) > kMaxCoordinate)
      throw Error(what + ": vertex " + std::to_string(vh.idx()) + " lies more than 1e9 m from the origin");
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
  // Every index in the file is checked before use (a bad one is an Error, not an exception from
  // std::vector::at), and byte ranges are checked without overflow (found by fuzzing).
  auto item = [&](const auto& list, int index, const std::string& what, const std::string& where) -> const auto& {
    if (index < 0 || static_cast<size_t>(index) >= list.size())
      throw Error(path + ": " + where + ": " + what + " " + std::to_string(index) + " does not exist");
    return list[static_cast<size_t>(index)];
  };
  // The bytes [offset, offset + count * stride - stride + elementBytes) of a view's buffer.
  auto bytesOf = [&](const tinygltf::Accessor& acc, size_t elementBytes, size_t defaultStride, const std::string& where) {
    const auto& view = item(model.bufferViews, acc.bufferView, "bufferView", where);
    const auto& buf = item(model.buffers, view.buffer, "buffer", where);
    const size_t stride = view.byteStride ? view.byteStride : defaultStride;
    if (stride < elementBytes) throw Error(path + ": " + where + ": byteStride " + std::to_string(stride) + " is smaller than an element");
    const size_t start = view.byteOffset + acc.byteOffset;
    if (view.byteOffset > buf.data.size() || acc.byteOffset > buf.data.size() || start > buf.data.size() ||
        (acc.count && (acc.count - 1 > (buf.data.size() - start) / stride || (acc.count - 1) * stride + elementBytes > buf.data.size() - start)))
      throw Error(path + ": " + where + ": accessor runs past its buffer");
    return std::pair<const uint8_t*, size_t>(buf.data.data() + start, stride);
  };
  TriMesh m;
  for (const auto& mesh : model.meshes) {
    const std::string where = "mesh '" + mesh.name + "'";
    for (const auto& prim : mesh.primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
      auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end()) continue;
      const auto& acc = item(model.accessors, it->second, "accessor", where + ": POSITION");
      if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.bufferView < 0)
        throw Error(path + ": " + where + ": POSITION must be float VEC3");
      if (acc.count > kMaxTriangles * 3) throw Error(path + ": " + where + ": more than 60,000,000 vertices");
      const auto [pos, stride] = bytesOf(acc, 12, 12, where + ": POSITION");
      std::vector<TriMesh::VertexHandle> vh;
      vh.reserve(acc.count);
      for (size_t i = 0; i < acc.count; ++i) {
        float p[3];
        std::memcpy(p, pos + i * stride, 12);
        vh.push_back(m.add_vertex({p[0], p[1], p[2]}));
      }
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        const auto& ia = item(model.accessors, prim.indices, "accessor", where + ": indices");
        const int ct = ia.componentType;
        if (ia.type != TINYGLTF_TYPE_SCALAR || (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                                ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
          throw Error(path + ": " + where + ": indices must be unsigned byte, short or int scalars");
        if (ia.count > kMaxTriangles * 3) throw Error(path + ": " + where + ": more than 20,000,000 triangles");
        const size_t cs = static_cast<size_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(ct)));
        const auto [ip, istride] = bytesOf(ia, cs, cs, where + ": indices");
        idx.reserve(ia.count);
        for (size_t i = 0; i < ia.count; ++i) {
          const uint8_t* p = ip + i * istride;
          uint32_t v = 0;
          if (cs == 1) {
            v = *p;
          } else if (cs == 2) {
            uint16_t u;
            std::memcpy(&u, p, 2);  // glTF data need not be aligned in memory
            v = u;
          } else {
            std::memcpy(&v, p, 4);
          }
          if (v >= vh.size()) throw Error(path + ": " + where + ": index " + std::to_string(v) + " out of range");
          idx.push_back(v);
        }
      } else {
        for (size_t i = 0; i < vh.size(); ++i) idx.push_back(static_cast<uint32_t>(i));
      }
      for (size_t i = 0; i + 2 < idx.size(); i += 3) {
        // A triangle with a repeated corner is degenerate (OpenMesh asserts on it): left out.
        if (idx[i] == idx[i + 1] || idx[i + 1] == idx[i + 2] || idx[i] == idx[i + 2]) continue;
        m.add_face(vh[idx[i]], vh[idx[i + 1]], vh[idx[i + 2]]);
      }
    }
  }
  return flatten(m, path);
}


// OBJ and OFF are read here rather than by OpenMesh, whose readers assert or allocate what a
// header claims on malformed files (found by fuzzing). Every statement is checked; an error names
// the line. PLY still goes to OpenMesh, after its header has been checked.
std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the mesh file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Splits a line into whitespace-separated tokens, dropping a '#' comment.
// The whitespace-separated words of a line (PLY: '#' is no comment there).
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> t;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) t.push_back(line.substr(i, j - i));
    i = j;
  }
  return t;
}

// The words of an OBJ or OFF line, without its '#' comment.
std::vector<std::string_view> tokens(std::string_view line) {
  if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  return words(line);
}

struct LineReader {
  const std::string& path;
  std::string_view text;
  size_t pos = 0;
  int line = 0;
  bool next(std::string_view& out) {
    if (pos >= text.size()) return false;
    const size_t nl = text.find('\n', pos);
    out = text.substr(pos, (nl == std::string_view::npos ? text.size() : nl) - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line;
    return true;
  }
  [[noreturn]] void fail(const std::string& why) const { throw Error(path + ":" + std::to_string(line) + ": " + why); }
  float number(std::string_view t) const {
    const std::string s(t);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v) || std::abs(v) > 1e30) fail("'" + s + "' is not a finite number");
    return static_cast<float>(v);
  }
  long integer(std::string_view t) const {
    const std::string s(t);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) fail("'" + s + "' is not a whole number");
    return v;
  }
};

void addPolygon(TriMesh& m, const std::vector<TriMesh::VertexHandle>& poly) {
  // A polygon with a repeated corner is degenerate: skipped, like OpenMesh's own readers do.
  for (size_t a = 0; a < poly.size(); ++a)
    for (size_t b = a + 1; b < poly.size(); ++b)
      if (poly[a] == poly[b]) return;
  m.add_face(poly);  // an invalid handle for a non-manifold face, which is then left out
}

void readObj(const std::string& path, const std::string& text, TriMesh& m) {
  LineReader r{path, text};
  std::vector<TriMesh::VertexHandle> vh, poly;
  std::string_view line;
  while (r.next(line)) {
    const auto t = tokens(line);
    if (t.empty()) continue;
    if (t[0] == "v") {
      if (t.size() < 4) r.fail("a vertex needs x, y and z");
      if (vh.size() >= kMaxTriangles * 3) r.fail("more than 60,000,000 vertices");
      vh.push_back(m.add_vertex({r.number(t[1]), r.number(t[2]), r.number(t[3])}));
    } else if (t[0] == "f") {
      if (t.size() < 4) r.fail("a face needs at least three corners");
      if (t.size() > 1001) r.fail("a face has more than 1,000 corners");
      poly.clear();
      for (size_t i = 1; i < t.size(); ++i) {
        const std::string_view corner = t[i].substr(0, t[i].find('/'));  // v, v/t, v//n, v/t/n: the v
        const long k = r.integer(corner);
        const long n = static_cast<long>(vh.size());
        const long index = k > 0 ? k - 1 : n + k;  // negative: counted back from the last vertex
        if (k == 0 || index < 0 || index >= n)
          r.fail("face corner '" + std::string(t[i]) + "' names vertex " + std::to_string(k) + " of " + std::to_string(n));
        poly.push_back(vh[static_cast<size_t>(index)]);
      }
      addPolygon(m, poly);
      if (m.n_faces() > kMaxTriangles) r.fail("more than 20,000,000 triangles");
    }
    // Other statements (vt, vn, o, g, s, usemtl, mtllib, l, ...) do not change the shape.
  }
}

void readOff(const std::string& path, const std::string& text, TriMesh& m) {
  LineReader r{path, text};
  std::string_view line;
  std::vector<std::string_view> t;
  auto nextTokens = [&](const char* what) {
    do {
      if (!r.next(line)) r.fail(std::string("the file ends before ") + what);
      t = tokens(line);
    } while (t.empty());
  };
  nextTokens("the OFF header");
  if (t[0] != "OFF") r.fail("expected 'OFF' (only the plain ASCII OFF format is read), found '" + std::string(t[0].substr(0, 20)) + "'");
  t.erase(t.begin());
  if (t.empty()) nextTokens("the vertex and face counts");
  if (t.size() < 2) r.fail("expected the vertex, face and edge counts");
  const long nv = r.integer(t[0]), nf = r.integer(t[1]);
  // Each vertex takes at least 6 bytes ("0 0 0\n") and each face 8 ("3 0 1 2\n"): counts the file
  // cannot hold are refused before anything is allocated for them.
  if (nv < 0 || nf < 0 || static_cast<size_t>(nv) > text.size() / 6 || static_cast<size_t>(nf) > text.size() / 8)
    r.fail(std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces do not fit in a file of " + std::to_string(text.size()) + " bytes");
  std::vector<TriMesh::VertexHandle> vh;
  vh.reserve(static_cast<size_t>(nv));
  for (long i = 0; i < nv; ++i) {
    nextTokens("the last vertex");
    if (t.size() < 3) r.fail("a vertex needs x, y and z");
    vh.push_back(m.add_vertex({r.number(t[0]), r.number(t[1]), r.number(t[2])}));
  }
  std::vector<TriMesh::VertexHandle> poly;
  for (long i = 0; i < nf; ++i) {
    nextTokens("the last face");
    const long k = r.integer(t[0]);
    if (k < 3 || k > 1000) r.fail("a face needs 3 to 1,000 corners, not " + std::to_string(k));
    if (t.size() < static_cast<size_t>(k) + 1) r.fail("the face lists fewer than its " + std::to_string(k) + " corners");
    poly.clear();
    for (long c = 1; c <= k; ++c) {
      const long index = r.integer(t[static_cast<size_t>(c)]);
      if (index < 0 || index >= nv) r.fail("face corner " + std::to_string(index) + " is not one of the " + std::to_string(nv) + " vertices");
      poly.push_back(vh[static_cast<size_t>(index)]);
    }
    addPolygon(m, poly);
    if (m.n_faces() > kMaxTriangles) r.fail("more than 20,000,000 triangles");
  }
}

// Checks a PLY file before OpenMesh reads it. The header: the known format lines only, element
// counts the file can hold, a bounded number of elements and properties. An ASCII body against the
// header (every value a finite number, every list count a whole number the rest of the file can
// hold): OpenMesh's ASCII reader never returns from some malformed bodies (a face line with a
// stray '-' in a number was found by fuzzing).
void checkPlyBeforeOpenMesh(const std::string& path, const std::string& text) {
  LineReader r{path, text};
  std::string_view line;
  if (!r.next(line) || words(line) != std::vector<std::string_view>{"ply"}) r.fail("a PLY file starts with the line 'ply'");
  static const std::vector<std::string_view> types = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                                      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  auto isType = [&](std::string_view t) { return std::find(types.begin(), types.end(), t) != types.end(); };
  int elements = 0, properties = 0;
  bool format = false, ascii = false;
  struct Element {
    long count = 0;
    std::vector<bool> isList;  // per property
  };
  std::vector<Element> schema;
  while (true) {
    if (!r.next(line) || r.pos > 65536) r.fail("no 'end_header' in the first 64 KiB");
    const auto t = words(line);
    if (t.empty()) r.fail("an empty line in the header");
    if (t[0] == "end_header" && t.size() == 1) break;
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (format || t.size() != 3 || (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian") || t[2] != "1.0")
        r.fail("expected one 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      format = true;
      ascii = t[1] == "ascii";
    } else if (t[0] == "element") {
      if (t.size() != 3) r.fail("expected 'element NAME COUNT'");
      const long n = r.integer(t[2]);
      if (n < 0 || static_cast<size_t>(n) > text.size()) r.fail("element count " + std::to_string(n) + " does not fit in the file");
      if (++elements > 16) r.fail("more than 16 elements");
      properties = 0;
      schema.push_back(Element{n, {}});
    } else if (t[0] == "property") {
      if (!elements) r.fail("a property before any element");
      const bool list = t.size() == 5 && t[1] == "list" && isType(t[2]) && isType(t[3]);
      if (!list && !(t.size() == 3 && isType(t[1]))) r.fail("expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      if (++properties > 64) r.fail("more than 64 properties in an element");
      schema.back().isList.push_back(list);
    } else {
      r.fail("unknown header line '" + std::string(t[0].substr(0, 20)) + "'");
    }
  }
  if (!format) r.fail("the header has no 'format' line");
  if (!ascii) return;
  // The body, value by value in the header's order.
  std::vector<std::string_view> values;
  size_t at = 0;
  auto nextValue = [&](const char* what) {
    while (at == values.size()) {
      if (!r.next(line)) r.fail(std::string("the file ends where ") + what + " was expected");
      values = words(line);
      at = 0;
    }
    return values[at++];
  };
  for (const Element& e : schema)
    for (long i = 0; i < e.count; ++i)
      for (bool list : e.isList) {
        if (!list) {
          r.number(nextValue("a value"));
          continue;
        }
        const long n = r.integer(nextValue("a list's count"));
        if (n < 0 || static_cast<size_t>(n) > text.size() - r.pos + values.size()) r.fail("list count " + std::to_string(n) + " does not fit in the file");
        for (long k = 0; k < n; ++k) r.number(nextValue("a list value"));
      }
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
  omlog().disable();
  omerr().disable();
  if (ext == ".obj" || ext == ".off") {
    const std::string text = readAll(path);
    if (ext == ".obj") readObj(path, text, m);
    else readOff(path, text, m);
    return flatten(m, path);
  }
  checkPlyBeforeOpenMesh(path, readAll(path));
  OpenMesh::IO::Options opt;
  if (!OpenMesh::IO::read_mesh(m, path, opt)) throw Error(path + ": the mesh file cannot be read as " + ext.substr(1));
  if (m.n_faces() > kMaxTriangles) throw Error(path + ": more than 20,000,000 triangles");
  return flatten(m, path);
}

}  // namespace gp
