// BVH import and export: every captured file in $GEPPETTO_SHARED/mocap imports and survives a
// round trip through the exporter; malformed files give errors that name the line and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "comms/error.h"
#include "mannequin/bvh.h"

namespace fs = std::filesystem;
using namespace gp;

namespace {

std::vector<std::string> sharedBvhFiles() {
  std::vector<std::string> out;
  const char* env = std::getenv("GEPPETTO_SHARED");
  if (!env) return out;
  const fs::path dir = fs::path(env) / "mocap";
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".bvh") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string errorOf(const std::string& text, const BvhOptions& o = {}) {
  try {
    parseBvh(text, "bad.bvh", o);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kSmall =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Chest\n"
    "\t{\n"
    "\t\tOFFSET 0 20 0\n"
    "\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 10 0\n"
    "\t\t}\n"
    "\t}\n"
    "\tJOINT Leg\n"
    "\t{\n"
    "\t\tOFFSET 10 -90 0\n"
    "\t\tCHANNELS 3 Yrotation Zrotation Xrotation\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "0 95 0 0 0 0 30 0 0 0 0 0\n"
    "10 95 5 90 0 0 0 45 0 10 20 30\n";

}  // namespace

TEST(Bvh, ParsesChannelOrdersPositionsAndLeafJoints) {
  const BvhClip c = parseBvh(kSmall, "small.bvh");
  ASSERT_EQ(c.skeleton().size(), 3);
  EXPECT_EQ(c.frameCount(), 2);
  EXPECT_NEAR(c.frameTime, 1.0 / 30.0, 1e-12);  // 0.0333333 rounds to 30 fps
  EXPECT_FLOAT_EQ(c.metresPerUnit, 0.01f);        // a 1.2 m figure in cm-sized numbers -> cm
  EXPECT_EQ(c.up, UpAxis::Y);
  EXPECT_TRUE(c.skeleton()[1].hasEndSite);
  EXPECT_FALSE(c.skeleton()[2].hasEndSite);  // leaf JOINT without End Site
  // Frame 0: chest rotated 30 degrees about x, so the end site moves towards -z... check the chest
  // rotation directly: R = Rx(30).
  const Pose p0 = c.clip.sample(0.0f);
  const glm::quat expect = glm::angleAxis(glm::radians(30.0f), glm::vec3(1, 0, 0));
  EXPECT_NEAR(std::fabs(glm::dot(p0.rotation[1], expect)), 1.0f, 1e-6f);
  // Frame 1: root Z=90 then X=0 then Y=0; leg order Y Z X = 10 20 30.
  const Pose p1 = c.clip.sample(c.clip.endTime());
  EXPECT_NEAR(p1.translation[0].x, 0.10f, 1e-6f);
  EXPECT_NEAR(p1.translation[0].z, 0.05f, 1e-6f);
  const glm::quat leg = glm::angleAxis(glm::radians(10.0f), glm::vec3(0, 1, 0)) *
                        glm::angleAxis(glm::radians(20.0f), glm::vec3(0, 0, 1)) *
                        glm::angleAxis(glm::radians(30.0f), glm::vec3(1, 0, 0));
  EXPECT_NEAR(std::fabs(glm::dot(p1.rotation[2], leg)), 1.0f, 1e-6f);
  // Root rotated 90 degrees about z: the chest (0, 0.2, 0) points along -x.
  const auto pos = jointPositions(c.skeleton(), p1);
  EXPECT_NEAR(pos[1].x, 0.10f - 0.20f, 1e-5f);
  EXPECT_NEAR(pos[1].y, 0.95f, 1e-5f);
}

TEST(Bvh, PositionChannelsReplaceTheOffset) {
  std::string t = kSmall;
  // Give the chest 6 channels whose position equals a different offset: the chest must sit there.
  t.replace(t.find("CHANNELS 3 Xrotation Yrotation Zrotation"), 40, "CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation");
  t.replace(t.find("0 95 0 0 0 0 30 0 0"), 19, "0 95 0 0 0 0 0 30 0 30 0 0");
  t.replace(t.find("10 95 5 90 0 0 0 45 0"), 21, "10 95 5 90 0 0 0 30 0 0 45 0");
  const BvhClip c = parseBvh(t, "pos.bvh", BvhOptions{.metresPerUnit = 0.01f});
  const auto pos = jointPositions(c.skeleton(), c.clip.sample(0.0f));
  EXPECT_NEAR(pos[1].y - pos[0].y, 0.30f, 1e-6f);  // replaced (0.30), not added (0.50)
}

TEST(Bvh, ErrorsNameTheLineAndTheReason) {
  std::string noBrace = kSmall;
  noBrace.erase(noBrace.find("\t}\n\tJOINT Leg"), 3);
  const std::string e1 = errorOf(noBrace);
  EXPECT_NE(e1.find("bad.bvh:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("missing '}'"), std::string::npos) << e1;

  std::string shortLine = kSmall;
  shortLine.replace(shortLine.find("10 95 5 90 0 0 0 45 0 10 20 30"), 30, "10 95 5 90 0 0 0 45 0 10 20");
  const std::string e2 = errorOf(shortLine);
  EXPECT_NE(e2.find("bad.bvh:25:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("11 values, expected 12"), std::string::npos) << e2;

  std::string neg = kSmall;
  neg.replace(neg.find("Frames: 2"), 9, "Frames: -3");
  const std::string e3 = errorOf(neg);
  EXPECT_NE(e3.find("bad.bvh:22:"), std::string::npos) << e3;
  EXPECT_NE(e3.find("negative frame count"), std::string::npos) << e3;

  std::string unk = kSmall;
  unk.replace(unk.find("Yrotation Zrotation Xrotation"), 9, "Wrotation");
  const std::string e4 = errorOf(unk);
  EXPECT_NE(e4.find("bad.bvh:18:"), std::string::npos) << e4;
  EXPECT_NE(e4.find("unknown channel 'Wrotation'"), std::string::npos) << e4;

  std::string truncated = kSmall;
  truncated.resize(truncated.size() - 20);
  const std::string e5 = errorOf(truncated);
  EXPECT_NE(e5.find("expected 12"), std::string::npos) << e5;

  const std::string e6 = errorOf(std::string(kSmall).replace(std::string(kSmall).find("Frames: 2"), 9, "Frames: 2000000"));
  EXPECT_NE(e6.find("limit"), std::string::npos) << e6;
  BvhOptions few;
  few.maxJoints = 2;
  const std::string e7 = errorOf(kSmall, few);
  EXPECT_NE(e7.find("maxJoints"), std::string::npos) << e7;
  EXPECT_NE(errorOf(std::string(kSmall).replace(std::string(kSmall).find("0.0333333"), 9, "abc")).find("Frame Time"), std::string::npos);
  EXPECT_NE(errorOf("").find("HIERARCHY"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kSmall) + "1 2 3\n").find("more motion data"), std::string::npos);
}

TEST(Bvh, MissingFileIsAnError) {
  EXPECT_THROW(loadBvh("/nonexistent/none.bvh"), Error);
}

TEST(Bvh, EulerDecompositionRoundTrips) {
  for (int i = 0; i < 2000; ++i) {
    const double x = std::fmod(i * 37.1, 360.0) - 180, y = std::fmod(i * 11.3, 180.0) - 90, z = std::fmod(i * 71.7, 360.0) - 180;
    const glm::dquat q = glm::angleAxis(glm::radians(z), glm::dvec3(0, 0, 1)) * glm::angleAxis(glm::radians(y), glm::dvec3(0, 1, 0)) *
                         glm::angleAxis(glm::radians(x), glm::dvec3(1, 0, 0));
    const glm::dvec3 e = glm::radians(eulerZYXDegrees(q));
    const glm::dquat r = glm::angleAxis(e.z, glm::dvec3(0, 0, 1)) * glm::angleAxis(e.y, glm::dvec3(0, 1, 0)) * glm::angleAxis(e.x, glm::dvec3(1, 0, 0));
    ASSERT_NEAR(std::fabs(glm::dot(q, r)), 1.0, 1e-9) << i;
  }
}

// Every shared capture: imports with sensible units, and export -> import gives the same joint
// world positions in every frame within 0.1 mm.
TEST(Bvh, EverySharedFileImportsAndRoundTrips) {
  const auto files = sharedBvhFiles();
  if (files.empty()) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent: no captured BVH files to test";
  EXPECT_EQ(files.size(), 12u);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const BvhClip a = loadBvh(f);
    ASSERT_GT(a.frameCount(), 0);
    // Units: every capture is of an adult, so the zero-pose figure is 1.2 .. 2.3 m.
    const auto restPos = jointPositions(a.skeleton(), Pose::rest(a.skeleton()));
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (auto p : restPos) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const float size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    EXPECT_GT(size, 1.2f);
    EXPECT_LT(size, 2.3f);
    EXPECT_EQ(a.up, UpAxis::Y);
    const double fps = 1.0 / a.frameTime;
    EXPECT_NEAR(fps, std::round(fps), 1e-9);
    // Round trip.
    std::vector<Pose> frames;
    for (int k = 0; k < a.frameCount(); ++k) frames.push_back(a.clip.keyPose(k));
    const std::string text = writeBvh(a.skeleton(), frames, a.frameTime);
    const BvhClip b = parseBvh(text, f + " (exported)");
    ASSERT_EQ(b.frameCount(), a.frameCount());
    ASSERT_EQ(b.skeleton().size(), a.skeleton().size());
    EXPECT_FLOAT_EQ(b.metresPerUnit, 1.0f);
    EXPECT_NEAR(b.frameTime, a.frameTime, 1e-12);
    double worst = 0;
    for (int k = 0; k < a.frameCount(); ++k) {
      const auto pa = jointPositions(a.skeleton(), a.clip.keyPose(k));
      const auto pb = jointPositions(b.skeleton(), b.clip.keyPose(k));
      for (size_t j = 0; j < pa.size(); ++j) worst = std::max(worst, static_cast<double>(glm::distance(pa[j], pb[j])));
    }
    EXPECT_LT(worst, 1e-4) << "worst joint error " << worst << " m";
    // Sampling between keys never produces NaN.
    const Pose mid = a.clip.sample(static_cast<float>(0.5 * a.frameTime * 3));
    EXPECT_TRUE(mid.finite());
  }
}
