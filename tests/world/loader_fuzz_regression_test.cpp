// Regression tests for what the loaders' fuzzers (tests/fuzz) found: each input here once crashed,
// hung or tripped a sanitizer, and must now give gp::Error naming the file and the place, or load.
#include <gtest/gtest.h>

#include <cmath>
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "comms/error.h"
#include "world/mesh.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

class LoaderRegression : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string p = (fs::temp_directory_path() / "gp_loader_regression_XXXXXX").string();
    dir_ = ::mkdtemp(p.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& bytes) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  // The gp::Error message of loading `bytes` as `name`, or "" when it loads.
  std::string errorOf(const std::string& name, const std::string& bytes) {
    const std::string p = write(name, bytes);
    try {
      loadMesh(p);
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(p, 0), 0u) << "the message starts with the file: " << m;
      return m;
    }
    return "";
  }
  fs::path dir_;
};

// OpenMesh's OBJ reader asserted (`!vhandles.empty()`) on a face whose corners name no vertex.
TEST_F(LoaderRegression, ObjFaceWithoutVertexIndices) {
  const std::string m = errorOf("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /2/1 3/3/1 2\n");
  EXPECT_NE(m.find("a.obj:4:"), std::string::npos) << m;
  EXPECT_NE(errorOf("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").find("b.obj:4: face corner '4' names vertex 4 of 3"), std::string::npos);
  EXPECT_NE(errorOf("c.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").find("c.obj:1:"), std::string::npos);
  // Still read: negative (relative) indices, v/t/n corners, quads, comments.
  EXPECT_EQ(errorOf("d.obj", "# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf -4/1/1 -3/1/1 -2//1 -1\n"), "");
}

// OpenMesh's OFF reader reserved what the header claimed (a hang, then out of memory).
TEST_F(LoaderRegression, OffCountsTheFileCannotHold) {
  const std::string m = errorOf("a.off", "OFF\n4000000000 1 4\n-1 0 -1\n1 0 -1\n1 0 1\n4 0 1 2 3\n");
  EXPECT_NE(m.find("a.off:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("do not fit"), std::string::npos) << m;
  EXPECT_NE(errorOf("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").find("b.off:6:"), std::string::npos);
  EXPECT_NE(errorOf("c.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n").find("ends before the last vertex"), std::string::npos);
  EXPECT_EQ(errorOf("d.off", "OFF\n# a triangle\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
}

// OpenMesh's PLY header reader spun on a mangled element line.
TEST_F(LoaderRegression, PlyMalformedHeader) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string m = errorOf("a.ply", head + "element face lement vertex 4\nproperty float x\nend_header\n");
  EXPECT_NE(m.find("a.ply:7:"), std::string::npos) << m;
  EXPECT_NE(errorOf("b.ply", head + "element face 99999999\nproperty list uchar int vertex_indices\nend_header\n").find("b.ply:7:"),
            std::string::npos);
  EXPECT_NE(errorOf("c.ply", head).find("end_header"), std::string::npos);
  EXPECT_EQ(errorOf("d.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
}

// OpenMesh's ASCII PLY reader never returned from a face line with a stray '-' inside a number
// (session 7's CI fuzzing): the body is checked against the header first.
TEST_F(LoaderRegression, PlyMalformedAsciiBody) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string m = errorOf("a.ply", head + "0 0 0\n1 0 0\n0 1 0\n0 0 1-3 0 2 1\n3 0 3 2\n3 1 2 0\n");
  EXPECT_NE(m.find("a.ply:13: '1-3' is not a finite number"), std::string::npos) << m;
  EXPECT_NE(errorOf("b.ply", head + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n-3 0 2 1\n").find("b.ply:14: list count -3"), std::string::npos);
  EXPECT_NE(errorOf("c.ply", head + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n").find("the file ends"), std::string::npos);
  EXPECT_EQ(errorOf("d.ply", head + "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"), "");
}

// OpenMesh's PLY reader never returned from a header whose end_header line went on
// ("end_header#ices0", session 9's CI fuzzing): our check had taken the '#' for a comment, as in OBJ.
TEST_F(LoaderRegression, PlyEndHeaderWithMoreOnItsLine) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string m = errorOf("a.ply", head + "end_header#ices0\n" + body);
  EXPECT_NE(m.find("a.ply:9: unknown header line 'end_header#ices0'"), std::string::npos) << m;
  EXPECT_NE(errorOf("b.ply", head + "end_header # done\n" + body).find("b.ply:9:"), std::string::npos);
  EXPECT_NE(errorOf("c.ply", "ply\nformat ascii 1.0 # text\n" + head.substr(std::string("ply\nformat ascii 1.0\n").size()) + "end_header\n" + body).find("c.ply:2:"),
            std::string::npos);
  EXPECT_EQ(errorOf("d.ply", head + "end_header\n" + body), "");
}

// A binary PLY with coordinates near float's range loaded with infinite positions once centred
// (session 9's fuzzing): such coordinates are refused, naming the vertex; NaN ones always were.
TEST_F(LoaderRegression, PlyBinaryVertexFarOutOrNotANumber) {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto body = [](float a, float b) {
    const float v[9] = {a, 0, 0, 1, 0, 0, 0, b, 0};
    std::string s(reinterpret_cast<const char*>(v), sizeof v);
    const uint8_t n = 3;
    const int32_t idx[3] = {0, 1, 2};
    s.append(reinterpret_cast<const char*>(&n), 1);
    s.append(reinterpret_cast<const char*>(idx), sizeof idx);
    return s;
  };
  const std::string m = errorOf("far.ply", head + body(-3e38f, 3e38f));
  EXPECT_NE(m.find("far.ply: vertex 0 lies more than 1e9 m from the origin"), std::string::npos) << m;
  EXPECT_NE(errorOf("nan.ply", head + body(0, std::nanf(""))).find("nan.ply: vertex 2 is not a finite point"), std::string::npos);
  EXPECT_EQ(errorOf("ok.ply", head + body(0, 1)), "");
}

// A glTF naming an accessor that does not exist threw std::out_of_range out of loadMesh.
TEST_F(LoaderRegression, GltfIndexThatDoesNotExist) {
  const std::string doc = R"({"asset": {"version": "2.0"},
    "meshes": [{"name": "m", "primitives": [{"attributes": {"POSITION": 7}}]}]})";
  const std::string m = errorOf("a.gltf", doc);
  EXPECT_NE(m.find("mesh 'm': POSITION: accessor 7 does not exist"), std::string::npos) << m;
}

// A glTF triangle with a repeated corner tripped an assertion in OpenMesh's add_face; such
// triangles are left out (here the only one, so the mesh has no triangles: an Error).
TEST_F(LoaderRegression, GltfDegenerateTriangle) {
  // Three positions, then the uint16 indices 0 0 1 (padded), base64: a data URI.
  const std::string doc = R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAEAAAA="}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]})";
  EXPECT_NE(errorOf("degenerate.gltf", doc).find("no triangles"), std::string::npos);
}

// GLB indices at an odd byte offset were read through a misaligned uint16_t pointer (UBSan).
TEST_F(LoaderRegression, GlbIndicesAtAnOddOffsetLoad) {
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint16_t idx[3] = {0, 1, 2};
  std::string bin(sizeof pos + 1, '\0');  // one pad byte: the indices start at byte 37
  std::memcpy(bin.data(), pos, sizeof pos);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  while (bin.size() % 4) bin.push_back('\0');
  std::string json = R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":)" + std::to_string(bin.size()) +
                     R"(}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":37,"byteLength":6}],)"
                     R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
                     R"({"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}],)"
                     R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}]})";
  while (json.size() % 4) json.push_back(' ');
  auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb = u32(0x46546C67) + u32(2) + u32(static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size())) +
                          u32(static_cast<uint32_t>(json.size())) + u32(0x4E4F534A) + json + u32(static_cast<uint32_t>(bin.size())) +
                          u32(0x004E4942) + bin;
  const std::string p = write("odd.glb", glb);
  const MeshPtr mesh = loadMesh(p);
  EXPECT_EQ(mesh->triangles(), 1u);
}

}  // namespace
}  // namespace gp
