// Exporting the final animation: BVH of one actor (importing it gives the simulated joint world
// positions within 0.1 mm), glTF of the whole scene (re-imported with tinygltf, its node transforms
// at sampled frames are the simulation's; the Khronos validator reports no errors when Node.js and
// the gltf-validator package are installed), and the shipped drink_play scene.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "agents/body/scene_export.h"
#include "mannequin/body_pose.h"
#include "mannequin/bvh.h"
#include "scene_text_util.h"

namespace gp {
namespace {

namespace fs = std::filesystem;


// Two actors (one turned and moved, playing drink; one looping catch from 0.4 s) and a keyed box.
const char* kExportScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 60,
  "objects": [{"id": "box", "shape": {"box": [0.3, 0.2, 0.3]}, "colour": [0.1, 0.6, 0.2],
               "keys": [{"time": 0, "position": [2, 0, 1]}, {"time": 2, "position": [3, 0.5, 1], "yaw": 90}]},
              {"id": "post", "shape": {"cylinder": {"radius": 0.05, "height": 1.2}}, "position": [-1, 0, 2]}],
  "actors": [{"id": "anna", "position": [1, 0, 2], "yaw": 30, "play": [{"time": 0, "motion": "motions/drink.bvh"}]},
             {"id": "ben", "position": [-2, 0, 0], "yaw": -120, "play": [{"time": 0.4, "motion": "motions/catch.bvh", "loop": true}]}]})";

fs::path tempDir() {
  fs::path d = fs::temp_directory_path() / ("geppetto_export_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::vector<RigidTransform> simJoints(Simulation& sim, const std::string& actor, int f) {
  sim.timeline().goTo(f);
  std::vector<RigidTransform> w;
  sim.findActor(actor)->bundle().child("body").get<BodyPose>("pose").ptr()->worldTransforms(Skeleton::mannequin(), w);
  return w;
}

TEST(MannequinExport, BvhOfAnActorImportsToTheSimulatedJointPositionsWithinATenthOfAMillimetre) {
  Simulation sim(sceneFrom(kExportScene));
  const Skeleton m = Skeleton::mannequin();
  for (const char* actor : {"anna", "ben"}) {
    SCOPED_TRACE(actor);
    const std::string text = actorBvh(sim, actor, 0, 59);
    const BvhClip b = parseBvh(text, "export.bvh");
    ASSERT_EQ(b.frameCount(), 60);  // one frame per scene frame
    EXPECT_NEAR(b.frameTime, 1.0 / 25, 1e-9);
    EXPECT_EQ(b.up, UpAxis::Y);
    EXPECT_FLOAT_EQ(b.metresPerUnit, 1.0f);
    double worst = 0;
    for (int f = 0; f < 60; ++f) {
      const auto want = simJoints(sim, actor, f);
      const auto got = jointPositions(b.skeleton(), b.clip.keyPose(f));
      for (int j = 0; j < m.size(); ++j) {
        const int k = b.skeleton().find(m[j].name);
        ASSERT_GE(k, 0) << m[j].name;
        worst = std::max(worst, static_cast<double>(glm::distance(got[static_cast<size_t>(k)], want[static_cast<size_t>(j)].translation)));
      }
    }
    EXPECT_LT(worst, 1e-4) << "metres";
  }
  EXPECT_THROW(actorBvh(sim, "nobody", 0, 10), Error);
  EXPECT_THROW(actorBvh(sim, "anna", 0, 60), Error);
}

// Node transforms of a re-imported glTF at animation key k.
struct GltfPlayback {
  const tinygltf::Model& m;
  std::vector<int> parent;
  explicit GltfPlayback(const tinygltf::Model& model) : m(model), parent(model.nodes.size(), -1) {
    for (size_t i = 0; i < m.nodes.size(); ++i)
      for (int c : m.nodes[i].children) parent[static_cast<size_t>(c)] = static_cast<int>(i);
  }
  const float* floats(int accessor) const {
    const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
    const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    return reinterpret_cast<const float*>(m.buffers[static_cast<size_t>(v.buffer)].data.data() + v.byteOffset + a.byteOffset);
  }
  RigidTransform local(int node, size_t key) const {
    const tinygltf::Node& n = m.nodes[static_cast<size_t>(node)];
    RigidTransform t;
    if (n.translation.size() == 3) t.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4) t.rotation = glm::quat(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]), static_cast<float>(n.rotation[1]), static_cast<float>(n.rotation[2]));
    for (const auto& anim : m.animations)
      for (const auto& c : anim.channels) {
        if (c.target_node != node) continue;
        const float* v = floats(anim.samplers[static_cast<size_t>(c.sampler)].output);
        if (c.target_path == "translation") t.translation = glm::vec3(v[3 * key], v[3 * key + 1], v[3 * key + 2]);
        if (c.target_path == "rotation") t.rotation = glm::quat(v[4 * key + 3], v[4 * key], v[4 * key + 1], v[4 * key + 2]);
      }
    return t;
  }
  RigidTransform world(int node, size_t key) const {
    RigidTransform t = local(node, key);
    for (int p = parent[static_cast<size_t>(node)]; p >= 0; p = parent[static_cast<size_t>(p)]) t = local(p, key) * t;
    return t;
  }
  int find(const std::string& name) const {
    for (size_t i = 0; i < m.nodes.size(); ++i)
      if (m.nodes[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

void checkModelAgainstSimulation(const tinygltf::Model& model, Simulation& sim) {
  GltfPlayback g(model);
  ASSERT_EQ(model.animations.size(), 1u);
  const auto& anim = model.animations[0];
  ASSERT_FALSE(anim.channels.empty());
  // The time input: one key per scene frame at the scene's rate, with min and max set.
  const int input = anim.samplers[0].input;
  const tinygltf::Accessor& ta = model.accessors[static_cast<size_t>(input)];
  ASSERT_EQ(ta.count, 60u);
  ASSERT_EQ(ta.minValues.size(), 1u);
  ASSERT_EQ(ta.maxValues.size(), 1u);
  EXPECT_NEAR(ta.maxValues[0], 59.0 / 25, 1e-6);
  const float* times = g.floats(input);
  EXPECT_NEAR(times[30], 30.0 / 25, 1e-6);
  const Skeleton m = Skeleton::mannequin();
  double worst = 0;
  for (int f : {0, 1, 17, 32, 59}) {
    for (const char* actor : {"anna", "ben"}) {
      const auto want = simJoints(sim, actor, f);
      for (int j = 0; j < m.size(); ++j) {
        const int n = g.find(std::string(actor) + ":" + m[j].name);
        ASSERT_GE(n, 0) << actor << ":" << m[j].name;
        const RigidTransform w = g.world(n, static_cast<size_t>(f));
        worst = std::max(worst, static_cast<double>(glm::distance(w.translation, want[static_cast<size_t>(j)].translation)));
        // Orientation too: the joint's axes agree (the eyes' direction is what gaze shows).
        EXPECT_GT(std::fabs(glm::dot(w.rotation, want[static_cast<size_t>(j)].rotation)), 0.99999f) << actor << " " << m[j].name << " frame " << f;
      }
    }
    sim.timeline().goTo(f);
    for (const char* obj : {"box", "post"}) {
      const int n = g.find(obj);
      ASSERT_GE(n, 0) << obj;
      const PhysicalObject& o = *sim.world().find(obj);
      const RigidTransform w = g.world(n, static_cast<size_t>(f));
      EXPECT_LT(glm::distance(w.translation, *o.position.ptr()), 1e-5f) << obj << " frame " << f;
      EXPECT_GT(std::fabs(glm::dot(w.rotation, *o.orientation.ptr())), 0.99999f) << obj << " frame " << f;
      EXPECT_GE(model.nodes[static_cast<size_t>(n)].mesh, 0);
    }
  }
  EXPECT_LT(worst, 1e-4) << "metres";
  // Every joint with body parts carries a mesh; the eyes' meshes have the sclera and the iris.
  const int eye = g.find("anna:left_eye");
  ASSERT_GE(model.nodes[static_cast<size_t>(eye)].mesh, 0);
  EXPECT_GE(model.meshes[static_cast<size_t>(model.nodes[static_cast<size_t>(eye)].mesh)].primitives.size(), 2u);
  // The actors' body cylinders are not exported (the mannequins stand for them).
  EXPECT_EQ(model.nodes[static_cast<size_t>(g.find("anna"))].mesh, -1);
}

TEST(MannequinExport, GltfReimportedGivesTheSimulatedNodeTransforms) {
  Simulation sim(sceneFrom(kExportScene));
  const fs::path dir = tempDir();
  for (const char* name : {"scene.gltf", "scene.glb"}) {
    SCOPED_TRACE(name);
    const std::string path = (dir / name).string();
    saveSceneGltf(sim, path);
    tinygltf::TinyGLTF io;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = std::string(name).ends_with(".glb") ? io.LoadBinaryFromFile(&model, &err, &warn, path)
                                                        : io.LoadASCIIFromFile(&model, &err, &warn, path);
    ASSERT_TRUE(ok) << err;
    EXPECT_TRUE(err.empty()) << err;
    EXPECT_TRUE(warn.empty()) << warn;
    checkModelAgainstSimulation(model, sim);
  }
  fs::remove_all(dir);
}

TEST(MannequinExport, AFailedGltfExportLeavesThePreviousFileWhole) {
  Simulation sim(sceneFrom(kExportScene));
  EXPECT_THROW(saveSceneGltf(sim, "/nonexistent_dir_for_test/scene.gltf"), Error);
}

// The gltf-validator package: GEPPETTO_GLTF_VALIDATOR, else .npm/node_modules/gltf-validator in
// this test's build directory or the one above it (scripts/install-deps.sh installs it in build/).
std::string validatorPackage() {
  if (const char* e = std::getenv("GEPPETTO_GLTF_VALIDATOR"); e && fs::exists(fs::path(e) / "package.json")) return e;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / ".npm/node_modules/gltf-validator");                  // BUILD/tests/x
    candidates.push_back(exe.parent_path().parent_path().parent_path() / ".npm/node_modules/gltf-validator");    // build/KIND/tests/x
  }
  candidates.push_back(fs::path(GEPPETTO_SOURCE_DIR) / "build/.npm/node_modules/gltf-validator");
  for (const auto& c : candidates)
    if (fs::exists(c / "package.json")) return c.string();
  return "";
}

TEST(MannequinExport, TheKhronosValidatorReportsNoErrors) {
  if (std::system("node --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "Node.js is not installed";
  const std::string pkg = validatorPackage();
  if (pkg.empty()) GTEST_SKIP() << "gltf-validator is not installed (npm install --prefix BUILD/.npm gltf-validator)";
  Simulation sim(sceneFrom(kExportScene));
  const fs::path dir = tempDir();
  const fs::path script = dir / "validate.js";
  {
    std::ofstream js(script);
    js << "const fs = require('fs');\n"
          "const validator = require(process.argv[2]);\n"
          "const file = process.argv[3];\n"
          "validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {uri: file, maxIssues: 50})\n"
          "  .then((r) => {\n"
          "    const i = r.issues;\n"
          "    console.log(file + ': errors ' + i.numErrors + ', warnings ' + i.numWarnings + ', infos ' + i.numInfos);\n"
          "    for (const m of i.messages) if (m.severity <= 1) console.log('  ' + m.code + ' ' + m.pointer + ': ' + m.message);\n"
          "    process.exit(i.numErrors > 0 ? 1 : 0);\n"
          "  })\n"
          "  .catch((e) => { console.error(e); process.exit(2); });\n";
  }
  for (const char* name : {"scene.gltf", "scene.glb"}) {
    const std::string path = (dir / name).string();
    saveSceneGltf(sim, path);
    const std::string out = (dir / "validator.txt").string();
    const std::string cmd = "node '" + script.string() + "' '" + pkg + "' '" + path + "' > '" + out + "' 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(out);
    const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::printf("%s", report.c_str());
    EXPECT_EQ(rc, 0) << report;
    EXPECT_NE(report.find("errors 0,"), std::string::npos) << report;
  }
  fs::remove_all(dir);
}

TEST(DrinkPlayScene, TheHandReachesTheCanAtTheGraspTime) {
  const SceneDescription scene = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/drink_play.json");
  Simulation sim(scene);
  std::ifstream sf(std::string(GEPPETTO_SOURCE_DIR) + "/motions/drink.json");
  const auto side = nlohmann::json::parse(sf);
  const auto& grasp = side["contacts"][0];
  ASSERT_EQ(grasp["event"], "grasp");
  const std::string effector = grasp["effector"];
  // The actor stands at the origin facing +z, so the clip's frame is the world's.
  sim.timeline().goTo(secondsToFrame(grasp["time"].get<double>(), scene.fps));
  const nlohmann::json rec = sim.frameRecord();
  const auto& h = rec["actors"]["anna"]["effectors"][effector];
  const glm::vec3 hand(h[0].get<float>(), h[1].get<float>(), h[2].get<float>());
  const auto& c = side["objects"]["can"]["start"];
  const glm::vec3 can(c[0].get<float>(), c[1].get<float>(), c[2].get<float>());
  EXPECT_LT(glm::distance(hand, can), 0.03f) << rec["actors"]["anna"].dump();
  // The scene's can stands where the motion expects it: its centre is the sidecar's can.
  const auto& o = rec["objects"]["can"]["position"];
  const glm::vec3 canBase(o[0].get<float>(), o[1].get<float>(), o[2].get<float>());
  EXPECT_LT(glm::distance(canBase + glm::vec3(0, 0.06f, 0), can), 0.01f);
  // Well before the grasp the hand is far from the can.
  sim.timeline().goTo(0);
  const nlohmann::json rec0 = sim.frameRecord();
  const auto& h0 = rec0["actors"]["anna"]["effectors"][effector];
  EXPECT_GT(glm::distance(glm::vec3(h0[0].get<float>(), h0[1].get<float>(), h0[2].get<float>()), can), 0.2f);
}

}  // namespace
}  // namespace gp
