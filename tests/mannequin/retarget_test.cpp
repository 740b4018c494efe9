// Rig mappings and retargeting: every shipped mapping loads, every shared capture is recognised by
// its joint names and plays on the mannequin with its feet on the floor and its head up.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "comms/error.h"
#include "mannequin/retarget.h"

namespace fs = std::filesystem;
using namespace gp;

TEST(RigMapping, ShippedMappingsLoadAndCoverTheSharedRigs) {
  const auto rigs = loadRigMappings();
  for (const char* n : {"cmu-motionbuilder", "cmu-3dsmax", "cmu-daz", "cmu-iclone", "sfu", "bandai-namco", "mannequin"}) {
    const RigMapping* r = findRig(rigs, n);
    ASSERT_NE(r, nullptr) << n;
    EXPECT_TRUE(hasRetargetRoles(*r)) << n;
  }
  // The mannequin's own skeleton is recognised as "mannequin".
  const RigMapping* m = detectRig(Skeleton::mannequin(), rigs);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->name, "mannequin");
}

TEST(RigMapping, BadMappingsAreRefusedWithTheirPath) {
  auto err = [](const char* text) {
    try {
      RigMapping::fromJson(nlohmann::json::parse(text), "x.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err(R"({"name":"a","roles":{"left_hnd":"LeftHand"}})").find("x.json: roles.left_hnd: unknown role"), std::string::npos);
  EXPECT_NE(err(R"({"roles":{}})").find("x.json: name"), std::string::npos);
  EXPECT_NE(err(R"({"name":"a","roles":{"pelvis":3}})").find("roles.pelvis"), std::string::npos);
  EXPECT_NE(err(R"({"name":"a","roles":{},"extra":1})").find("extra: unknown key"), std::string::npos);
}

// The loader itself, on files: bad syntax and a number too large for a double (which the JSON
// parser reports as out_of_range, not parse_error) both name the file.
TEST(RigMapping, BadFilesAreRefusedWithTheirPath) {
  const fs::path dir = fs::temp_directory_path() / ("gp_rig_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto err = [&](const char* name, const char* text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    try {
      RigMapping::load(p.string());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string syntax = err("syntax.json", R"({"name":"a",)");
  EXPECT_NE(syntax.find("syntax.json: not valid JSON"), std::string::npos) << syntax;
  const std::string huge = err("huge.json", R"({"name":"a","roles":{},"scale":1e999})");
  EXPECT_NE(huge.find("huge.json: not valid JSON"), std::string::npos) << huge;
  fs::remove_all(dir);
}

TEST(Retarget, EverySharedCaptureIsDetectedAndPlaysOnTheMannequin) {
  const char* env = std::getenv("GEPPETTO_SHARED");
  const fs::path dir = env ? fs::path(env) / "mocap" : fs::path();
  if (!env || !fs::is_directory(dir)) GTEST_SKIP() << "GEPPETTO_SHARED/mocap is absent";
  const auto rigs = loadRigMappings();
  const Skeleton m = Skeleton::mannequin();
  const float hip = mannequinHipHeight(m);
  EXPECT_NEAR(hip, 0.97f, 1e-4f);
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".bvh") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const BvhClip b = loadBvh(f);
    const RigMapping* r = detectRig(b.skeleton(), rigs);
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->name, fs::path(f).parent_path().filename().string());
    RetargetReport rep;
    const MotionClip c = importMotion(f, rigs, "", m, {}, &rep);
    ASSERT_EQ(c.keyCount(), b.frameCount());
    // The source's leg length in metres matches SOURCES.md (0.79..0.98 m).
    EXPECT_GT(rep.sourceLegLength, 0.75f);
    EXPECT_LT(rep.sourceLegLength, 1.0f);
    int headUp = 0, footNearFloor = 0;
    // Walking clips: the mannequin faces the way it travels (pelvis and head +z), so sides and
    // facing were derived correctly from positions alone.
    const glm::vec3 travel = c.keyPose(c.keyCount() - 1).translation[0] - c.keyPose(0).translation[0];
    const glm::vec3 tdir = glm::normalize(glm::vec3(travel.x, 0, travel.z));
    double facePelvis = 0, faceHead = 0;
    for (int k = 0; k < c.keyCount(); ++k) {
      const Pose& p = c.keyPose(k);
      ASSERT_TRUE(p.finite());
      const auto pos = jointPositions(m, p);
      const float floorY = -hip;
      const float lowFoot = std::min(pos[static_cast<size_t>(m.joint(Role::LeftFoot))].y, pos[static_cast<size_t>(m.joint(Role::RightFoot))].y);
      if (std::fabs(lowFoot - (floorY + 0.07f)) < 0.15f) ++footNearFloor;
      const auto w = forwardKinematics(m, p);
      facePelvis += glm::dot(w[0].rotation * glm::vec3(0, 0, 1), tdir);
      faceHead += glm::dot(w[static_cast<size_t>(m.joint(Role::Head))].rotation * glm::vec3(0, 0, 1), tdir);
      if (pos[static_cast<size_t>(m.joint(Role::Head))].y - pos[static_cast<size_t>(m.joint(Role::Pelvis))].y > 0.45f) ++headUp;
    }
    facePelvis /= c.keyCount();
    faceHead /= c.keyCount();
    std::printf("%-60s leg %.3f m  travel %.2f m  facing pelvis %.2f head %.2f  unreached %d\n", f.c_str(), rep.sourceLegLength,
                glm::length(glm::vec2(travel.x, travel.z)), facePelvis, faceHead, rep.unreachedTargets);
    if (glm::length(glm::vec2(travel.x, travel.z)) > 1.5f) {
      EXPECT_GT(facePelvis, 0.6);
      EXPECT_GT(faceHead, 0.6);
    }
    // iClone's pelvis height is frozen (SOURCES.md): its feet leave the floor; every other clip
    // keeps a foot within 15 cm of the floor in at least 80 % of frames.
    if (r->name != "cmu-iclone") EXPECT_GT(footNearFloor, c.keyCount() * 8 / 10);
    // The upper body stays upright (131_01 crouches deeply for a while).
    EXPECT_GT(headUp, c.keyCount() * 7 / 10);
  }
}
