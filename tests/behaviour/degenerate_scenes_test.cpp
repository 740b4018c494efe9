// Degenerate scenes (issue 10): scenes at the edges of what the format allows must run to their
// last frame through gp::Simulation with no crash and no NaN or infinity anywhere in the dump
// record (nlohmann::json would write a NaN as null, so the records are checked value by value).
// Also the shortest motions the BVH loader accepts or refuses: zero frames and one frame.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "agents/scene/simulation.h"
#include "comms/error.h"
#include "mannequin/bvh.h"
#include "mannequin/motion_clip.h"

namespace gp {
namespace {

// The JSON path of the first number in `j` that is not finite, or "".
std::string firstNonFinite(const nlohmann::json& j, const std::string& path = "") {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : (path.empty() ? "(root)" : path);
  if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      if (auto p = firstNonFinite(j[i], path + "[" + std::to_string(i) + "]"); !p.empty()) return p;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (auto p = firstNonFinite(it.value(), path + "." + it.key()); !p.empty()) return p;
  }
  return "";
}

// Runs every frame forwards, then scrubs back to a few of them, checking each frame's record
// (with everyFrame false, only the last frame's: a record of 100,000 objects is slow to build).
// Returns the last frame's record.
nlohmann::json runToEnd(Simulation& sim, bool everyFrame = true) {
  const int n = sim.timeline().length();
  nlohmann::json last;
  for (int f = 0; f < n; ++f) {
    sim.timeline().goTo(f);
    if (!everyFrame && f < n - 1) continue;
    last = sim.frameRecord();
    EXPECT_EQ(last["frame"], f);
    const std::string bad = firstNonFinite(last);
    EXPECT_EQ(bad, "") << "frame " << f << ": a value that is not finite at " << bad;
    if (!bad.empty()) break;
  }
  if (!everyFrame) return last;
  for (int f : {0, n / 2, n - 1}) {
    sim.timeline().goTo(f);
    EXPECT_EQ(firstNonFinite(sim.frameRecord()), "") << "revisited frame " << f;
  }
  sim.timeline().goTo(n - 1);
  return sim.frameRecord();
}

// The sanitizer build (10-50 times slower) builds the big scene at a fifth of the size; the
// ordinary build at the full 100,000 objects.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GP_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define GP_UNDER_ASAN 1
#endif
#ifdef GP_UNDER_ASAN
constexpr int kManyObjects = 20'000;
#else
constexpr int kManyObjects = 100'000;
#endif

SceneDescription sceneWithBody(const std::string& body, int frames = 50) {
  return parseSceneText(R"({"format": "geppetto-scene/1", "fps": 25, "frames": )" + std::to_string(frames) + ", " + body + "}",
                        "degenerate.json");
}

TEST(DegenerateScenes, ZeroObjectsAndZeroActors) {
  Simulation sim(sceneWithBody(R"("objects": [], "actors": [])"));
  const auto rec = runToEnd(sim);
  EXPECT_TRUE(rec["objects"].empty());
  EXPECT_TRUE(rec["actors"].empty());
  EXPECT_TRUE(rec["events"].empty());
}

TEST(DegenerateScenes, ActorAloneInAnEmptyWorld) {
  Simulation sim(sceneWithBody(R"("actors": [{"id": "anna", "destinations": [[0, 0, 5]]}])"));
  const auto rec = runToEnd(sim);
  EXPECT_TRUE(rec["objects"].empty());
  ASSERT_TRUE(rec["actors"].contains("anna"));
}

TEST(DegenerateScenes, OneHundredThousandObjects) {
  SceneDescription s;
  s.frames = 3;
  s.objects.reserve(kManyObjects);
  for (int i = 0; i < kManyObjects; ++i) {
    ObjectDesc o;
    o.id = "o" + std::to_string(i);
    o.shape.box = {0.3f, 0.5f, 0.3f};
    o.position = {static_cast<float>(i % 400) * 0.5f, 0.0f, static_cast<float>(i / 400) * 0.5f};
    if (i % 1000 == 0) o.flags = {"moving", "avoid"}, o.velocity = glm::vec3(1, 0, 0);
    s.objects.push_back(std::move(o));
  }
  ActorDesc a;
  a.id = "anna";
  a.position = {100, 0, 60};  // among the objects
  s.actors.push_back(a);
  Simulation sim(s);
  const auto rec = runToEnd(sim, /*everyFrame=*/false);
  EXPECT_EQ(rec["objects"].size(), static_cast<size_t>(kManyObjects));
  // The moving ones moved: 2 frames at 1 m/s and 25 fps from x = (1000 % 400) * 0.5 = 100 m.
  EXPECT_NEAR(rec["objects"]["o1000"]["position"][0].get<double>(), 100.08, 1e-4);
}

TEST(DegenerateScenes, ActorsAtTheSamePosition) {
  Simulation sim(sceneWithBody(R"("actors": [
      {"id": "a", "position": [1, 0, 1], "destinations": [[1, 0, 5]]},
      {"id": "b", "position": [1, 0, 1], "destinations": [[1, 0, 5]]},
      {"id": "c", "position": [1, 0, 1], "yaw": 180,
       "requests": [{"time": 0, "kind": "immediate", "object": "a"}]}])"));
  const auto rec = runToEnd(sim);
  EXPECT_EQ(rec["actors"].size(), 3u);
}

TEST(DegenerateScenes, AnObjectAtTheActorsEye) {
  // A small ball where the eyes are (about 1.6 m up), looked at and monitored: the direction to it
  // is zero or nearly so.
  Simulation sim(sceneWithBody(R"("objects": [
      {"id": "fly", "shape": {"sphere": 0.01}, "position": [0, 1.6, 0.05], "features": {"interest": 1}},
      {"id": "inside", "shape": {"box": [0.1, 0.1, 0.1]}, "position": [0, 0.9, 0]}],
    "actors": [{"id": "anna", "features": {"interest": 1},
      "requests": [{"time": 0, "kind": "immediate", "object": "fly"},
                   {"time": 0.2, "kind": "immediate", "location": [0, 1.6, 0.05]},
                   {"time": 0.4, "kind": "monitor", "object": "inside", "interval": 0.1}]}])"));
  const auto rec = runToEnd(sim);
  EXPECT_TRUE(rec["objects"].contains("fly"));
}

TEST(DegenerateScenes, DestinationsOnTopOfEachOther) {
  Simulation sim(sceneWithBody(R"("actors": [{"id": "anna", "position": [0, 0, 0],
      "destinations": [[0, 0, 0], [0, 0, 0], [3, 0, 3], [3, 0, 3], [3, 0, 3], [0, 0, 0]]}])"));
  runToEnd(sim);
}

TEST(DegenerateScenes, ADestinationInsideAnObstacle) {
  Simulation sim(sceneWithBody(R"("objects": [
      {"id": "block", "shape": {"box": [4, 2, 4]}, "position": [0, 0, 6], "flags": ["avoid", "occluding"]}],
    "actors": [{"id": "anna", "destinations": [[0, 0, 6]]},
               {"id": "bob", "position": [0, 0, 6], "destinations": [[0, 0, 10]]}])"));
  runToEnd(sim);
}

TEST(DegenerateScenes, AnObstacleWiderThanTheWorld) {
  // Every position of a scene is within 1,000 km of the origin; this wall spans 2,000 km and
  // covers every actor.
  Simulation sim(sceneWithBody(R"("objects": [
      {"id": "wall", "shape": {"box": [2000000, 3, 2000000]}, "position": [0, 0, 0], "flags": ["avoid", "occluding"]},
      {"id": "pole", "shape": {"cylinder": {"radius": 1000000, "height": 1}}, "position": [0, 0, 0], "flags": ["avoid"]}],
    "actors": [{"id": "anna", "destinations": [[10, 0, 10]],
                "requests": [{"time": 0, "kind": "immediate", "object": "wall"}]},
               {"id": "far", "position": [999999, 0, -999999], "destinations": [[-999999, 0, 999999]]}])"));
  const auto rec = runToEnd(sim);
  EXPECT_TRUE(rec["objects"].contains("wall"));
}

TEST(DegenerateScenes, ASingleFrameScene) {
  Simulation sim(sceneWithBody(R"("objects": [{"id": "box", "shape": {"box": [1, 1, 1]}, "velocity": [1, 0, 0]}],
    "actors": [{"id": "anna", "destinations": [[0, 0, 5]]}])", /*frames=*/1));
  runToEnd(sim);
}

// The shortest motions: a BVH with no frames is refused (naming the file and the line), and one
// with one frame is a clip of one key that every kind of sampling holds still.
const char* kOneJointHierarchy = R"(HIERARCHY
ROOT hips
{
  OFFSET 0 0.9 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  End Site
  {
    OFFSET 0 0.5 0
  }
}
MOTION
)";

TEST(DegenerateMotion, AZeroLengthMotionIsRefusedWithItsLine) {
  const std::string text = std::string(kOneJointHierarchy) + "Frames: 0\nFrame Time: 0.04\n";
  try {
    parseBvh(text, "empty.bvh");
    FAIL() << "a BVH with no frames loaded";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("empty.bvh:12"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Frames: 0"), std::string::npos) << msg;
  }
}

TEST(DegenerateMotion, AOneFrameClipHoldsItsPoseEverywhere) {
  const std::string text = std::string(kOneJointHierarchy) + "Frames: 1\nFrame Time: 0.04\n0.1 0.9 0.2 10 20 30\n";
  const BvhClip c = parseBvh(text, "one.bvh", BvhOptions{.metresPerUnit = 1.0f, .up = UpAxis::Y});
  ASSERT_EQ(c.frameCount(), 1);
  EXPECT_EQ(c.clip.duration(), 0.0f);
  const Pose key = c.clip.keyPose(0);
  for (Playback mode : {Playback::Once, Playback::Loop})
    for (float t : {-5.0f, 0.0f, 0.02f, 1.0f, 1e6f}) {
      const Pose p = c.clip.sample(t, mode);
      ASSERT_TRUE(p.finite()) << t;
      EXPECT_EQ(p.translation, key.translation) << t;
      for (size_t j = 0; j < p.rotation.size(); ++j) EXPECT_NEAR(std::abs(glm::dot(p.rotation[j], key.rotation[j])), 1.0f, 1e-6f) << t;
    }
  // Played on an actor, looped and once, blended over each other: still finite and still the key.
  auto clip = std::make_shared<MotionClip>(c.clip);
  MotionPlayer player;
  player.play(ClipPlay{.clip = clip, .start = 0.0f, .mode = Playback::Loop});
  player.play(ClipPlay{.clip = clip, .start = 0.5f, .mode = Playback::Once, .blendIn = 0.0f});
  Pose out;
  for (float t : {0.0f, 0.25f, 0.5f, 0.75f, 100.0f}) {
    ASSERT_TRUE(player.sample(t, out)) << t;
    ASSERT_TRUE(out.finite()) << t;
    EXPECT_NEAR(out.translation[0].x, key.translation[0].x, 1e-6f) << t;
  }
}

}  // namespace
}  // namespace gp
