// The body mesh: closed coloured parts on every bone, eyes with a light sclera and a dark iris.
#include <gtest/gtest.h>

#include <map>

#include "mannequin/body_mesh.h"

using namespace gp;

namespace {
float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }
}  // namespace

TEST(BodyMesh, EveryPartIsClosedAndFollowsAJoint) {
  const Skeleton s = Skeleton::mannequin();
  const auto parts = buildBodyMesh(s);
  std::vector<bool> covered(static_cast<size_t>(s.size()), false);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& p : parts) {
    SCOPED_TRACE(p.name);
    ASSERT_GE(p.joint, 0);
    covered[static_cast<size_t>(p.joint)] = true;
    ASSERT_EQ(p.positions.size(), p.normals.size());
    ASSERT_EQ(p.indices.size() % 3, 0u);
    ASSERT_GT(p.indices.size(), 0u);
    // Closed: every undirected edge is used by exactly two triangles, in opposite directions.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t t = 0; t < p.indices.size(); t += 3)
      for (int e = 0; e < 3; ++e) edges[{p.indices[t + e], p.indices[t + (e + 1) % 3]}]++;
    for (const auto& [e, n] : edges) {
      ASSERT_EQ(n, 1);
      ASSERT_EQ(edges.count({e.second, e.first}), 1u);
    }
    for (auto v : p.positions) {
      const glm::vec3 w = glm::vec3(p.bind * glm::vec4(v, 1));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
    // Normals point outwards: away from the part's centroid on average.
    glm::vec3 c(0.0f);
    for (auto v : p.positions) c += v;
    c /= static_cast<float>(p.positions.size());
    float out = 0;
    for (size_t i = 0; i < p.positions.size(); ++i) out += glm::dot(p.normals[i], p.positions[i] - c);
    EXPECT_GT(out, 0.0f);
  }
  for (int j = 0; j < s.size(); ++j) EXPECT_TRUE(covered[static_cast<size_t>(j)]) << s[j].name;
  // A 1.75 m figure standing on y = -0.97 (root at the hips).
  EXPECT_NEAR(lo.y, -0.97f, 0.03f);
  EXPECT_NEAR(hi.y - lo.y, 1.75f, 0.05f);
}

TEST(BodyMesh, EyesHaveALightScleraAndADarkIrisInFront) {
  const Skeleton s = Skeleton::mannequin();
  const auto parts = buildBodyMesh(s);
  for (const char* side : {"left", "right"}) {
    const BodyPart* sclera = nullptr;
    const BodyPart* iris = nullptr;
    for (const auto& p : parts) {
      if (p.name == std::string(side) + "_eye_sclera") sclera = &p;
      if (p.name == std::string(side) + "_eye_iris") iris = &p;
    }
    ASSERT_TRUE(sclera && iris);
    EXPECT_EQ(sclera->joint, iris->joint);
    EXPECT_GT(luminance(sclera->colour), 0.8f);
    EXPECT_LT(luminance(iris->colour), 0.2f);
    float zs = -1, zi = -1;
    for (auto v : sclera->positions) zs = std::max(zs, v.z);
    for (auto v : iris->positions) zi = std::max(zi, v.z);
    EXPECT_GT(zi, zs + 0.001f);  // the iris shows in front of the sclera
  }
}
