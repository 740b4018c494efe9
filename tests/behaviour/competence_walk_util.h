#pragma once
// Shared by the competence tests that walk (competence_walk_test, competence_search_test): a run
// recording the dump and the actor's floor point, and the check that the actor stood where it stood
// relative to the can in the original drinking motion and drank.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "competence_test_util.h"

namespace gp::test::walk {

using nlohmann::json;

inline constexpr double kFps = 30;
inline constexpr float kCanHalfHeight = 0.06f;  // m
// Where the can stood in the original drinking motion, in the actor's floor frame (x left, z ahead).
inline const glm::vec2 kOriginalCan(0.25f, 0.36f);

// A run with the dump and, per frame, the actor's floor point and heading (the body object the
// navigation agent moves; the dump gives the pelvis).
struct WalkRun {
  std::vector<json> dump;
  std::vector<glm::vec3> floor;
  std::vector<float> yaw;  // deg
};
// Runs assets/scenes/FILE, with the actor moved to `at` facing `yawDeg` when given.
inline WalkRun run(const char* file, const char* actor, std::optional<glm::vec3> at = std::nullopt, double yawDeg = 0) {
  SceneDescription s = loadScene(repoPath(std::string("assets/scenes/") + file));
  for (ActorDesc& a : s.actors)
    if (a.id == actor && at) {
      a.position = *at;
      a.yaw = yawDeg;
    }
  Simulation sim(s);
  WalkRun r;
  const Actor& a = *sim.findActor(actor);
  for (int f = 0; f < s.frames; ++f) {
    sim.timeline().goTo(f);
    r.dump.push_back(sim.frameRecord());
    r.floor.push_back(*a.body().position.ptr());
    r.yaw.push_back(static_cast<float>(a.yawDeg()));
  }
  return r;
}

inline glm::vec3 v3(const json& j) { return test::v3(j); }
// o[key], or null when the dump leaves the key out (the const operator[] must not be used on a
// missing key: an assertion, or undefined behaviour with NDEBUG).
inline const json& field(const json& o, const char* key) {
  static const json none;
  return o.is_object() && o.contains(key) ? o[key] : none;
}
// The phase of the actor's competence, "" when it has none running.
inline std::string phaseOf(const json& actor) {
  const json& c = field(actor, "competence");
  return c.is_object() ? c.value("phase", "") : "";
}
inline glm::vec3 canCentre(const json& rec) {
  const json& c = rec["objects"]["can1"];
  return v3(c["position"]) + test::q4(c["orientation"]) * glm::vec3(0, kCanHalfHeight, 0);
}
inline int motionFrame(int start, double t) { return start + static_cast<int>(std::ceil(t * kFps - 1e-6)); }

// The can in the actor's floor frame at frame f (x to its left, z ahead).
inline glm::vec2 canSeenFrom(const WalkRun& r, int f) {
  const glm::vec3 d = v3(r.dump[static_cast<size_t>(f)]["objects"]["can1"]["position"]) - r.floor[static_cast<size_t>(f)];
  const float y = glm::radians(r.yaw[static_cast<size_t>(f)]);
  return glm::vec2(d.x * std::cos(y) - d.z * std::sin(y), d.x * std::sin(y) + d.z * std::cos(y));
}
inline float bearingDeg(glm::vec2 v) { return glm::degrees(std::atan2(v.x, v.y)); }

struct Stand {
  float standError = 0;    // m, the can in the actor's frame from where it was in the motion
  float bearingError = 0;  // deg
  float palmToCan = 0;     // m, at the grasp
};

// Arrived where it stood relative to the can in the original motion (within 5 cm, the can's bearing
// within 5 degrees), standing still, then the competence ran and the palm met the can at the grasp
// within `palm` (1 cm: as with a can moved within reach), and the can went with the hand to the mouth.
inline Stand expectStoodAndDrank(const WalkRun& r, int start, float palm = 0.01f) {
  Stand out;
  const glm::vec2 seen = canSeenFrom(r, start);
  const glm::vec3 at = r.floor[static_cast<size_t>(start)];
  out.standError = glm::length(seen - kOriginalCan);
  out.bearingError = std::fabs(bearingDeg(seen) - bearingDeg(kOriginalCan));
  EXPECT_LT(out.standError, 0.05f) << "the can at (" << seen.x << ", " << seen.y << ") in the actor's frame; standing at (" << at.x
                                   << ", " << at.z << ") facing " << r.yaw[static_cast<size_t>(start)] << " deg";
  EXPECT_LT(out.bearingError, 5.0f);
  const json& a = r.dump[static_cast<size_t>(start)]["actors"]["anna"];
  EXPECT_EQ(phaseOf(a), "running");
  EXPECT_EQ(a["speed"].get<double>(), 0.0) << "standing when it starts";
  const int grasp = motionFrame(start, 1.3);
  EXPECT_LT(grasp, static_cast<int>(r.dump.size()));
  if (grasp >= static_cast<int>(r.dump.size())) return out;
  const json& g = r.dump[static_cast<size_t>(grasp)];
  bool contact = false;
  for (const auto& e : g["events"]) contact |= e["type"] == "competence_contact" && e.value("object", "") == "can1";
  EXPECT_TRUE(contact) << "no competence_contact with can1 at frame " << grasp;
  out.palmToCan = glm::length(v3(g["actors"]["anna"]["effectors"]["left_hand"]) - canCentre(g));
  EXPECT_LT(out.palmToCan, palm) << "palm to can at the grasp";
  // The can goes with the hand to the mouth (2.3 s).
  const int mouth = motionFrame(start, 2.3);
  EXPECT_LT(mouth, static_cast<int>(r.dump.size()));
  if (mouth < static_cast<int>(r.dump.size())) {
    EXPECT_GT(v3(r.dump[static_cast<size_t>(mouth)]["objects"]["can1"]["position"]).y - v3(r.dump[0]["objects"]["can1"]["position"]).y, 0.2f);
  }
  return out;
}

}  // namespace gp::test::walk
