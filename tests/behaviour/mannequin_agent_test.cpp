// The mannequin agent: it stands where its body object is, plays the scene's clips, turns its head
// and eyes as the attention manager's comms say, and publishes the body comms of the contract.
#include <gtest/gtest.h>

#include <fstream>

#include "agents/body/mannequin_agent.h"
#include "agents/scene/simulation.h"
#include "scene_text_util.h"
#include "mannequin/bvh.h"
#include "mannequin/retarget.h"

namespace gp {
namespace {


// Attention parameters that keep an attention manager (when there is one) from turning the head
// and shoulders, for tests of the clip alone.
const char* kStill = R"({"keep_head_still": true, "keep_shoulders_still": true, "look_forward": 1})";

template <class T>
const T& body(const Simulation& sim, const std::string& actor, const std::string& name) {
  return *sim.findActor(actor)->bundle().child("body").get<T>(name).ptr();
}

MannequinAgent& agentOf(Simulation& sim, const std::string& id) {
  return static_cast<MannequinAgent&>(*sim.timeline().findAgent("mannequin." + id));
}

nlohmann::json sidecar(const std::string& name) {
  std::ifstream f(std::string(GEPPETTO_SOURCE_DIR) + "/motions/" + name + ".json");
  return nlohmann::json::parse(f);
}
glm::vec3 v3(const nlohmann::json& j) { return glm::vec3(j[0].get<float>(), j[1].get<float>(), j[2].get<float>()); }

// An agent that runs before the mannequin (the attention manager's phase) and records the eyes it
// sees: in frame 0 that is the value from before frame 0.
struct EyesReader final : Agent {
  const Comm<glm::vec3>& eyes;
  std::vector<glm::vec3> seen;
  explicit EyesReader(const Comm<glm::vec3>& e) : Agent("test.eyes_reader"), eyes(e) {}
  Phase phase() const override { return Phase::Attention; }
  void advanceFrame(const FrameContext&) override { seen.push_back(*eyes.ptr()); }
};

TEST(MannequinAgent, StandsOnItsBodyObjectFacingItsHeadingWithValuesBeforeFrameZero) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 10,
    "actors": [{"id": "anna", "position": [2, 0, 3], "yaw": 90, "attention": )" + std::string(kStill) + "}]}"));
  auto& reader = sim.timeline().add<EyesReader>(sim.findActor("anna")->bundle().child("body").get<glm::vec3>("eyes"));
  sim.timeline().goTo(0);
  ASSERT_EQ(reader.seen.size(), 1u);
  // What a reader sees in frame 0 (the value before frame 0) is the standing pose's.
  EXPECT_LT(glm::distance(reader.seen[0], body<glm::vec3>(sim, "anna", "eyes")), 1e-6f);
  auto check = [&](const char* when) {
    SCOPED_TRACE(when);
    const glm::vec3 eyes = body<glm::vec3>(sim, "anna", "eyes");
    EXPECT_NEAR(eyes.y, 1.66f, 0.02f);
    // Facing +x (yaw 90): the eyes are in front of the body, i.e. at larger x.
    EXPECT_NEAR(eyes.x, 2.0f + 0.085f + 0.02f, 0.01f);
    EXPECT_NEAR(eyes.z, 3.0f, 1e-4f);
    for (const char* foot : {"left_foot", "right_foot"}) EXPECT_NEAR(body<glm::vec3>(sim, "anna", foot).y, 0.0f, 2e-3f) << foot;
    // +x is the actor's left before turning; turned 90 deg about +y its left is -z.
    EXPECT_LT(body<glm::vec3>(sim, "anna", "left_hand").z, 2.9f);
    EXPECT_GT(body<glm::vec3>(sim, "anna", "right_hand").z, 3.1f);
    EXPECT_NEAR(body<glm::vec3>(sim, "anna", "pelvis").y, 0.97f, 1e-4f);
    // The eyes look ahead (an attention manager may aim them somewhat, never behind).
    EXPECT_GT(body<glm::vec3>(sim, "anna", "gaze_dir").x, 0.8f);
    EXPECT_EQ(body<glm::vec3>(sim, "anna", "head"), eyes);
    const BodyPose& p = body<BodyPose>(sim, "anna", "pose");
    EXPECT_NEAR(p.root.translation.y, 0.97f, 1e-5f);
    EXPECT_NEAR(glm::distance(p.root.translation, glm::vec3(2, 0.97f, 3)), 0.0f, 1e-5f);
  };
  check("frame 0");
  sim.timeline().goTo(5);
  check("frame 5");
}

TEST(MannequinAgent, PlaysDrinkAndTheHandReachesTheCanWhereTheActorStands) {
  // Placed at (1, 0, -2) facing -x (yaw -90): the sidecar's positions, given in the clip's floor
  // frame, must come out turned and moved with the actor.
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 30, "frames": 170,
    "actors": [{"id": "anna", "position": [1, 0, -2], "yaw": -90, "attention": )" + std::string(kStill) + R"(,
                "play": [{"time": 0, "motion": "motions/drink.bvh"}]}]})"));
  const auto j = sidecar("drink");
  const glm::quat q = glm::angleAxis(glm::radians(-90.0f), glm::vec3(0, 1, 0));
  const glm::vec3 at(1, 0, -2);
  for (const auto& c : j["contacts"]) {
    const int f = c["frame"].get<int>();  // the clip and the scene are both 30 fps
    sim.timeline().goTo(f);
    const glm::vec3 want = at + q * v3(c["position"]);
    const glm::vec3 got = body<glm::vec3>(sim, "anna", c["effector"].get<std::string>());
    EXPECT_LT(glm::distance(got, want), 0.005f) << c.dump();
  }
  // Every frame is the clip placed by the root: joint positions agree with the clip's own FK.
  const MotionClip clip = importMotion(std::string(GEPPETTO_SOURCE_DIR) + "/motions/drink.bvh", loadRigMappings());
  const Skeleton m = Skeleton::mannequin();
  const RigidTransform root{q, at + glm::vec3(0, 0.97f, 0)};
  std::vector<RigidTransform> w;
  for (int f = 0; f < 163; f += 9) {
    sim.timeline().goTo(f);
    body<BodyPose>(sim, "anna", "pose").worldTransforms(m, w);
    const auto want = jointPositions(m, clip.sample(static_cast<float>(f / 30.0)), root);
    for (size_t i = 0; i < want.size(); ++i) EXPECT_LT(glm::distance(w[i].translation, want[i]), 1e-4f) << f << " joint " << i;
  }
  // The planted feet stay on the ground while drinking.
  sim.timeline().goTo(100);
  EXPECT_NEAR(body<glm::vec3>(sim, "anna", "left_foot").y, 0.0f, 0.01f);
}

TEST(MannequinAgent, ActorsPlayingOneFileShareOneClip) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 50,
    "actors": [{"id": "a", "play": [{"time": 0, "motion": "motions/catch.bvh"}]},
               {"id": "b", "position": [3, 0, 0], "play": [{"time": 1, "motion": "motions/catch.bvh", "loop": true}]}]})"));
  const auto& pa = agentOf(sim, "a").player().plays();
  const auto& pb = agentOf(sim, "b").player().plays();
  ASSERT_EQ(pa.size(), 2u);  // standing underneath, then the clip
  ASSERT_EQ(pb.size(), 2u);
  EXPECT_EQ(pa[1].clip.get(), pb[1].clip.get());
  EXPECT_EQ(pb[1].mode, Playback::Loop);
  EXPECT_FLOAT_EQ(pb[1].start, 1.0f);
}

TEST(MannequinAgent, AClipStartingLaterFadesInFromStanding) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 30, "frames": 90,
    "actors": [{"id": "a", "attention": )" + std::string(kStill) + R"(, "play": [{"time": 1, "motion": "motions/catch.bvh"}]}]})"));
  const MotionClip clip = importMotion(std::string(GEPPETTO_SOURCE_DIR) + "/motions/catch.bvh", loadRigMappings());
  const Skeleton m = Skeleton::mannequin();
  const RigidTransform root{glm::quat(1, 0, 0, 0), glm::vec3(0, 0.97f, 0)};
  auto handAt = [&](int f) {
    sim.timeline().goTo(f);
    return body<glm::vec3>(sim, "a", "left_hand");
  };
  const glm::vec3 rest = handAt(10);
  // Before the start: standing. A quarter of a second after: the clip's own pose.
  EXPECT_LT(glm::distance(handAt(29), rest), 1e-5f);
  const glm::vec3 clipHand = forwardKinematics(m, clip.sample(0.5f), root)[static_cast<size_t>(m.joint(Role::LeftHand))].apply(glm::vec3(-0.02f, -0.085f, 0));
  EXPECT_LT(glm::distance(handAt(45), clipHand), 1e-4f);
  // Half-way through the fade the hand is between the two, not at either.
  const glm::vec3 mid = handAt(34);
  const glm::vec3 clipMid = forwardKinematics(m, clip.sample(4.0f / 30), root)[static_cast<size_t>(m.joint(Role::LeftHand))].apply(glm::vec3(-0.02f, -0.085f, 0));
  ASSERT_GT(glm::distance(clipMid, rest), 0.01f);  // the clip does not start from the rest pose
  EXPECT_GT(glm::distance(mid, rest), 1e-3f);
  EXPECT_GT(glm::distance(mid, clipMid), 1e-3f);
}

TEST(MannequinAgent, ABadMotionNamesTheActorAndThePlayEntry) {
  try {
    Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 50,
      "actors": [{"id": "zed", "play": [{"time": 0, "motion": "motions/drink.bvh"}, {"time": 1, "motion": "no/such/clip.bvh"}]}]})"));
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("actor 'zed': play[1].motion"), std::string::npos) << m;
    EXPECT_NE(m.find("clip.bvh"), std::string::npos) << m;
  }
}

// The attention manager's gaze comms driven by hand: an Attention-phase agent (after any attention
// manager) writes the test's values every frame, declaring the comms if nobody has.
struct FakeGaze final : Agent {
  double yaw = 0, pitch = 0, shoulder = 0;
  bool onTarget = false;
  glm::vec3 fixation{0, 1.6f, 10};
  Comm<double>*yawC, *pitchC, *shoulderC;
  Comm<bool>* onTargetC;
  Comm<glm::vec3>* fixationC;
  template <class T>
  static Comm<T>* comm(CommBundle& b, const char* name) {
    if (b.find(name)) return &b.get<T>(name);
    return &b.addContinuous<T>(name, T{});
  }
  explicit FakeGaze(Actor& a) : Agent("test.fake_gaze") {
    CommBundle& g = a.bundle().child("gaze");
    yawC = comm<double>(g, "head_yaw");
    pitchC = comm<double>(g, "head_pitch");
    shoulderC = comm<double>(g, "shoulder_yaw");
    onTargetC = comm<bool>(g, "eyes_on_target");
    fixationC = comm<glm::vec3>(g, "fixation");
  }
  Phase phase() const override { return Phase::Attention; }
  void advanceFrame(const FrameContext&) override {
    yawC->set(yaw);
    pitchC->set(pitch);
    shoulderC->set(shoulder);
    onTargetC->set(onTarget);
    fixationC->set(fixation);
  }
};

TEST(MannequinAgent, HeadTorsoAndEyesFollowTheGazeComms) {
  // Standing until 1 s, then drinking (the grasp is at clip time 1.3 s, scene frame 69).
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 30, "frames": 80,
    "actors": [{"id": "anna", "yaw": 0, "play": [{"time": 1, "motion": "motions/drink.bvh"}]}]})"));
  FakeGaze& g = sim.timeline().add<FakeGaze>(*sim.findActor("anna"));
  auto set = [&](auto& field, auto value) {
    field = value;
    sim.timeline().invalidateFrom(0);
  };
  const Skeleton m = Skeleton::mannequin();
  auto headYawDeg = [&] {
    const glm::vec3 f = body<glm::quat>(sim, "anna", "head_orientation") * glm::vec3(0, 0, 1);
    return glm::degrees(std::atan2(f.x, f.z));
  };
  auto chestYawDeg = [&] {
    std::vector<RigidTransform> w;
    body<BodyPose>(sim, "anna", "pose").worldTransforms(m, w);
    const glm::vec3 f = w[static_cast<size_t>(m.joint(Role::Chest))].rotation * glm::vec3(0, 0, 1);
    return glm::degrees(std::atan2(f.x, f.z));
  };
  sim.timeline().goTo(2);
  EXPECT_NEAR(headYawDeg(), 0.0, 1e-3);
  // Head 60 deg to the left, shoulders 20: the chest turns 20, the head 60 in all.
  set(g.yaw, 60.0);
  set(g.shoulder, 20.0);
  sim.timeline().goTo(2);
  EXPECT_NEAR(chestYawDeg(), 20.0, 0.5);
  EXPECT_NEAR(headYawDeg(), 60.0, 0.5);
  // With the shoulders turned the drinking hand still reaches the can at the grasp (the arm is
  // almost straight there, so the turned shoulder can leave it a little short); turning the torso
  // without re-solving the arm would carry the hand away with the chest.
  {
    const auto j = sidecar("drink");
    sim.timeline().goTo(69);
    const glm::vec3 can = v3(j["contacts"][0]["position"]);
    EXPECT_LT(glm::distance(body<glm::vec3>(sim, "anna", "left_hand"), can), 0.03f);
    set(g.shoulder, 0.0);
    sim.timeline().goTo(69);
    EXPECT_LT(glm::distance(body<glm::vec3>(sim, "anna", "left_hand"), can), 0.005f);
    set(g.shoulder, 20.0);
  }
  // Beyond the neck's and head's reach the head stops at their limits (40 + 45 deg) over the torso.
  set(g.yaw, 90.0);
  set(g.shoulder, 0.0);
  sim.timeline().goTo(2);
  EXPECT_NEAR(headYawDeg(), 85.0, 0.5);
  // Pitch up 20 deg: the head's forward axis points up.
  set(g.yaw, 0.0);
  set(g.pitch, 20.0);
  sim.timeline().goTo(2);
  {
    const glm::vec3 f = body<glm::quat>(sim, "anna", "head_orientation") * glm::vec3(0, 0, 1);
    EXPECT_NEAR(glm::degrees(std::asin(f.y)), 20.0, 0.5);
  }
  // Eyes on a point to the front right and a little low: gaze_dir points from the eyes at it.
  set(g.pitch, 0.0);
  set(g.onTarget, true);
  set(g.fixation, glm::vec3(-1.0f, 1.2f, 3.0f));
  sim.timeline().goTo(2);
  {
    const glm::vec3 eyes = body<glm::vec3>(sim, "anna", "eyes");
    const glm::vec3 want = glm::normalize(glm::vec3(-1.0f, 1.2f, 3.0f) - eyes);
    EXPECT_GT(glm::dot(body<glm::vec3>(sim, "anna", "gaze_dir"), want), std::cos(glm::radians(1.0f)));
    EXPECT_FALSE(body<bool>(sim, "anna", "eyes_clamped"));
  }
  // A point behind the head: the eyes stop at their limit and say so.
  set(g.fixation, glm::vec3(-3.0f, 1.6f, -1.0f));
  sim.timeline().goTo(2);
  EXPECT_TRUE(body<bool>(sim, "anna", "eyes_clamped"));
  {
    const glm::vec3 d = body<glm::vec3>(sim, "anna", "gaze_dir");
    EXPECT_NEAR(glm::degrees(std::atan2(d.x, d.z)), -35.0, 1.0);
  }
  // Eyes off target: straight ahead in the head.
  set(g.onTarget, false);
  sim.timeline().goTo(2);
  EXPECT_GT(glm::dot(body<glm::vec3>(sim, "anna", "gaze_dir"), glm::vec3(0, 0, 1)), 0.9999f);
}

TEST(MannequinAgent, TheProjectsOwnMotionsAreTakenAsTheyAreNotRetargeted) {
  // importMotion of a file on the mannequin gives the file's own poses (pelvis in the root frame):
  // retargeting would have removed the clip's mean head and hand rotation.
  const std::string path = std::string(GEPPETTO_SOURCE_DIR) + "/motions/drink.bvh";
  const BvhClip raw = loadBvh(path);
  const MotionClip c = importMotion(path, loadRigMappings());
  ASSERT_EQ(c.keyCount(), raw.frameCount());
  const Skeleton m = Skeleton::mannequin();
  double worst = 0, worstRot = 0;
  for (int k = 0; k < c.keyCount(); k += 7) {
    const auto a = forwardKinematics(m, c.keyPose(k), RigidTransform{glm::quat(1, 0, 0, 0), glm::vec3(0, 0.97f, 0)});
    const auto b = forwardKinematics(raw.skeleton(), raw.clip.keyPose(k));
    for (size_t j = 0; j < a.size(); ++j) {
      worst = std::max(worst, static_cast<double>(glm::distance(a[j].translation, b[j].translation)));
      worstRot = std::max(worstRot, 1.0 - std::fabs(static_cast<double>(glm::dot(a[j].rotation, b[j].rotation))));
    }
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worstRot, 1e-6);
  // BodyPose keeps a pose exactly.
  const Pose p = c.keyPose(40);
  const RigidTransform root{glm::angleAxis(0.3f, glm::vec3(0, 1, 0)), glm::vec3(1, 0.97f, 2)};
  const Pose back = BodyPose::fromPose(p, root).toPose(m);
  for (int j = 0; j < m.size(); ++j) {
    EXPECT_EQ(back.rotation[static_cast<size_t>(j)], p.rotation[static_cast<size_t>(j)]);
    EXPECT_LT(glm::distance(back.translation[static_cast<size_t>(j)], p.translation[static_cast<size_t>(j)]), 1e-6f);
  }
}

TEST(MannequinAgent, HundredActorsPlayingOneClip) {
  std::string actors;
  for (int i = 0; i < 100; ++i)
    actors += std::string(i ? "," : "") + R"({"id": "a)" + std::to_string(i) + R"(", "position": [)" + std::to_string(i % 10 * 2) + ", 0, " +
              std::to_string(i / 10 * 2) + R"(], "attention": )" + kStill + R"(, "play": [{"time": 0, "motion": "motions/walk.bvh", "loop": true}]})";
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 50, "actors": [)" + actors + "]}"));
  const auto* clip = agentOf(sim, "a0").player().plays()[1].clip.get();
  for (int i = 1; i < 100; ++i) ASSERT_EQ(agentOf(sim, "a" + std::to_string(i)).player().plays()[1].clip.get(), clip);
  sim.timeline().goTo(49);
  // Each actor walks its own clip in place of its body object: the same pose, moved.
  const BodyPose& p0 = body<BodyPose>(sim, "a0", "pose");
  const BodyPose& p57 = body<BodyPose>(sim, "a57", "pose");
  for (int j = 0; j < kRoleCount; ++j)
    if (j != static_cast<int>(Role::LeftEye) && j != static_cast<int>(Role::RightEye)) {  // eyes: each actor's own gaze
      EXPECT_EQ(p0.rotation[static_cast<size_t>(j)], p57.rotation[static_cast<size_t>(j)]) << j;
    }
  EXPECT_LT(glm::distance(p57.root.translation - p0.root.translation, glm::vec3(14, 0, 10)), 1e-5f);
}

TEST(MannequinAgent, ScrubbingGivesTheSameBodyAsAFreshRun) {
  const std::string text = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 120,
    "actors": [{"id": "a", "play": [{"time": 0.5, "motion": "motions/place.bvh", "loop": true}]}]})";
  Simulation s1(sceneFrom(text)), s2(sceneFrom(text));
  s1.timeline().goTo(119);
  s1.timeline().goTo(37);
  s2.timeline().goTo(37);
  EXPECT_EQ(s1.frameRecord().dump(), s2.frameRecord().dump());
  const BodyPose& a = body<BodyPose>(s1, "a", "pose");
  const BodyPose& b = body<BodyPose>(s2, "a", "pose");
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(BodyPose)), 0);
  EXPECT_TRUE(s1.frameRecord()["actors"]["a"].contains("effectors"));
}

}  // namespace
}  // namespace gp
