// The world: objects as comms, keyed and ballistic motion, the spatial index, features, bumps,
// meshes, and the simulation's determinism through the dump.
#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <filesystem>
#include <fstream>
#include <set>

#include "agents/scene/simulation.h"
#include "scene_text_util.h"
#include "world/mesh.h"

namespace gp {
namespace {


TEST(WorldMotion, KeyedObjectsAreExactlyAtTheirKeysAndMoveAtConstantVelocity) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 200,
    "objects": [{"id": "car", "shape": {"box": [1.8, 1.4, 4.2]}, "flags": ["avoid", "moving"],
                 "keys": [{"time": 0, "position": [-20, 0, 10]}, {"time": 6, "position": [20, 0, 10]}]}]})"));
  PhysicalObject& car = *sim.world().find("car");
  sim.timeline().goTo(0);
  EXPECT_EQ(*car.position.ptr(), glm::vec3(-20, 0, 10));
  sim.timeline().goTo(150);
  EXPECT_EQ(*car.position.ptr(), glm::vec3(20, 0, 10));
  for (int f : {1, 40, 149}) {
    sim.timeline().goTo(f);
    EXPECT_NEAR(car.velocity.ptr()->x, 40.0 / 6.0, 1e-4) << f;
    EXPECT_NEAR(car.position.ptr()->x, -20 + 40.0 * f / 150, 1e-4) << f;
  }
  sim.timeline().goTo(170);
  EXPECT_EQ(*car.velocity.ptr(), glm::vec3(0));
}

TEST(WorldMotion, BallisticFollowsTheProjectileEquationsWithinAMillimetre) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 150,
    "objects": [{"id": "ball", "shape": {"sphere": 0.11},
      "ballistic": {"launch_time": 1.0, "from": [0, 1.5, 30], "speed": 22, "elevation": 50, "azimuth": 180, "drag": 0.0}}]})"));
  PhysicalObject& ball = *sim.world().find("ball");
  const double el = glm::radians(50.0), az = glm::radians(180.0);
  for (int f = 0; f < 150; ++f) {
    sim.timeline().goTo(f);
    const double t = std::max(0.0, f / 25.0 - 1.0);
    glm::dvec3 p(22 * std::cos(el) * std::sin(az) * t, 1.5 + 22 * std::sin(el) * t - 0.5 * 9.81 * t * t,
                 30 + 22 * std::cos(el) * std::cos(az) * t);
    if (p.y <= 0) continue;  // landed
    EXPECT_NEAR(ball.position.ptr()->x, p.x, 1e-3) << f;
    EXPECT_NEAR(ball.position.ptr()->y, p.y, 1e-3) << f;
    EXPECT_NEAR(ball.position.ptr()->z, p.z, 1e-3) << f;
  }
}

TEST(WorldMotion, DragShortensTheFlight) {
  auto landing = [](double drag) {
    Simulation sim(sceneFrom(std::string(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 200,
      "objects": [{"id": "ball", "shape": {"sphere": 0.11}, "ballistic": {"launch_time": 0, "from": [0, 1.5, 0],
      "speed": 22, "elevation": 45, "azimuth": 0, "drag": )") + std::to_string(drag) + "}}]}"));
    sim.timeline().goTo(199);
    return sim.world().find("ball")->position.ptr()->z;
  };
  const float noDrag = landing(0), withDrag = landing(0.01);
  EXPECT_NEAR(noDrag, 22 * 22 / 9.81, 3.0);  // range formula, plus the launch height
  EXPECT_LT(withDrag, noDrag * 0.85f);
  EXPECT_GT(withDrag, 0.0f);
}

// Picks a prop up at frame 30, carries it along +x, puts it down at 61 (it stays where it was left
// until a key takes it back), as a hand action would; the frame number is its only state.
class Carrier final : public Agent {
 public:
  explicit Carrier(PhysicalObject& o) : Agent("carrier"), o_(o) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& c) override {
    if (c.frame < 30 || c.frame > 61) return;
    if (c.frame == 61) {
      o_.position.release();
      return;
    }
    if (!o_.position.held()) o_.position.hold(index());
    o_.position.set(*o_.position.ptr() + glm::vec3(0.1f, 0, 0));
  }

 private:
  PhysicalObject& o_;
};

// Props on one key, a keyed car and a carried box; frames [0, 120).
struct Props {
  Timeline t{{.fps = 25, .length = 120}};
  World w{t, 2.0f};
  PhysicalObject* car;
  PhysicalObject* box;
  explicit Props(int props) {
    for (int i = 0; i < props; ++i)
      w.addObject("p" + std::to_string(i), makeBox({0.5f, 1, 0.5f}), {}).position.setKey(0, {3.0f * (i % 30), 0, 3.0f * (i / 30) + 10});
    car = &w.addObject("car", makeBox({1.8f, 1.4f, 4.2f}), {.moving = true, .avoid = true});
    car->position.setKey(0, {-20, 0, 0});
    car->position.setKey(100, {20, 0, 0});
    box = &w.addObject("box", makeBox({0.3f, 0.3f, 0.3f}), {});
    box->position.setKey(0, {0, 0, -5});
    w.addAgents();
    t.add<Carrier>(*box);
  }
  std::vector<std::vector<uint8_t>> states() {
    std::vector<std::vector<uint8_t>> out;
    for (int f = 0; f < t.length(); ++f) {
      t.goTo(f);
      out.push_back(t.captureState());
    }
    return out;
  }
};

TEST(WorldMotion, PropsOnOneKeyAreLeftOutOfThePerFrameWork) {
  Props s(500);
  const uint32_t car = s.car->index(), box = s.box->index();
  s.t.goTo(10);
  EXPECT_EQ(s.w.mobile(), std::vector<uint32_t>({car})) << "only the keyed car can move before the box is picked up";
  s.t.goTo(40);
  EXPECT_EQ(s.w.mobile(), std::vector<uint32_t>({car, box})) << "the carried box moves";
  // The grid follows the carried box and, scrubbed back, finds it where it was.
  auto near = [&](glm::vec3 p) {
    bool found = false;
    s.w.within(p, 0.2f, [&](const PhysicalObject& o) { found |= &o == s.box; });
    return found;
  };
  s.t.goTo(90);  // left at x = 3.1 since frame 61
  EXPECT_NEAR(s.box->position.ptr()->x, 3.1f, 1e-4f);
  EXPECT_TRUE(near({3.1f, 0, -5}));
  EXPECT_FALSE(near({0, 0, -5}));
  EXPECT_EQ(*s.box->velocity.ptr(), glm::vec3(0)) << "left, it stands still";
  s.t.goTo(45);
  EXPECT_NEAR(s.box->velocity.ptr()->x, 0.1f * 25, 1e-3f) << "carried, its velocity is recorded";
  s.t.goTo(20);
  EXPECT_TRUE(near({0, 0, -5}));
  EXPECT_EQ(s.box->position.ptr()->x, 0.0f);
  // 500 props add nothing to a frame's state.
  Props few(0);
  few.t.goTo(20);
  EXPECT_EQ(s.t.captureState().size(), few.t.captureState().size());
}

TEST(WorldMotion, EditsThatMakeAPropStillOrMovingMatchAFreshRunBitForBit) {
  // Compute, scrub and edit one scene; build the end result directly in another; every frame's
  // state must be the same bytes.
  Props edited(40);
  edited.t.goTo(119);
  for (int f : {70, 5, 33, 100, 61, 0}) edited.t.goTo(f);
  edited.car->position.removeKey(100);               // the car becomes a still prop
  edited.t.goTo(80);
  edited.w.find("p7")->position.setKey(50, {1, 0, 1});  // a prop starts to move
  edited.t.goTo(30);
  edited.box->position.setKey(40, {0, 0, -5});       // a key takes the carried box back at 40
  edited.t.goTo(119);
  const auto got = edited.states();

  Props fresh(40);
  fresh.car->position.removeKey(100);
  fresh.w.find("p7")->position.setKey(50, {1, 0, 1});
  fresh.box->position.setKey(40, {0, 0, -5});
  const auto want = fresh.states();
  ASSERT_EQ(got.size(), want.size());
  for (size_t f = 0; f < got.size(); ++f) ASSERT_EQ(got[f], want[f]) << "frame " << f;
  fresh.t.goTo(45);
  EXPECT_NEAR(fresh.box->position.ptr()->x, 0.6f, 1e-5f) << "the key at 40 took it back; carried again from there";
  EXPECT_EQ(*fresh.car->velocity.ptr(), glm::vec3(0)) << "the car on one key stands still";
}

TEST(WorldIndex, GridQueriesMatchBruteForce) {
  Timeline t({.length = 2});
  World w(t, 2.0f);
  uint64_t s = 99;
  auto rnd = [&](float lo, float hi) {
    s = mix64(s);
    return lo + (hi - lo) * static_cast<float>(unitDouble(s));
  };
  for (int i = 0; i < 2000; ++i) {
    PhysicalObject& o = w.addObject("o" + std::to_string(i), makeBox({rnd(0.1f, 3), 1, rnd(0.1f, 3)}), {});
    o.position.setKey(0, {rnd(-100, 100), 0, rnd(-100, 100)});
    o.orientation.setKey(0, glm::angleAxis(rnd(0, 6.28f), glm::vec3(0, 1, 0)));
  }
  w.addAgents();
  t.goTo(0);
  for (int q = 0; q < 200; ++q) {
    const glm::vec3 p(rnd(-110, 110), 0, rnd(-110, 110));
    const float r = rnd(0.5f, 25);
    std::set<uint32_t> got, want;
    w.within(p, r, [&](PhysicalObject& o) { got.insert(o.index()); });
    for (PhysicalObject* o : w.all()) {
      const glm::vec3 c = o->centre();
      const float reach = r + o->footprintRadius();
      if ((c.x - p.x) * (c.x - p.x) + (c.z - p.z) * (c.z - p.z) <= reach * reach) want.insert(o->index());
    }
    ASSERT_EQ(got, want) << "query " << q;
    // A cone is a subset of the disc, and contains every object whose centre lies in it.
    const float a = rnd(0, 6.28f);
    const glm::vec3 dir(std::sin(a), 0, std::cos(a));
    std::set<uint32_t> cone;
    w.inCone(p, dir, 45, r, [&](PhysicalObject& o) { cone.insert(o.index()); });
    for (uint32_t i : cone) EXPECT_TRUE(want.count(i));
    for (uint32_t i : want) {
      const glm::vec3 d = w.object(i).centre() - p;
      const float len = std::sqrt(d.x * d.x + d.z * d.z);
      if (len > 1e-3f && (d.x * dir.x + d.z * dir.z) / len > std::cos(glm::radians(44.0f))) { EXPECT_TRUE(cone.count(i)) << i; }
    }
  }
}

TEST(WorldIndex, FlagListsHoldExactlyTheFlaggedObjects) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "frames": 10,
    "objects": [{"id": "a", "shape": {"box": [1,1,1]}, "flags": ["avoid"]},
                {"id": "b", "shape": {"box": [1,1,1]}, "flags": ["occluding", "avoid"]},
                {"id": "c", "shape": {"box": [1,1,1]}, "flags": ["moving"]}],
    "actors": [{"id": "anna"}]})"));
  auto ids = [](const std::vector<PhysicalObject*>& v) {
    std::set<std::string> s;
    for (auto* o : v) s.insert(o->id());
    return s;
  };
  EXPECT_EQ(ids(sim.world().avoid()), (std::set<std::string>{"a", "b", "anna"}));
  EXPECT_EQ(ids(sim.world().occluding()), (std::set<std::string>{"b"}));
  EXPECT_EQ(ids(sim.world().moving()), (std::set<std::string>{"c", "anna"}));
  EXPECT_EQ(ids(sim.world().people()), (std::set<std::string>{"anna"}));
}

TEST(WorldFeatures, NotPresentIsNotZeroAndSubstitutesAndReactionsApply) {
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "frames": 10,
    "objects": [{"id": "bin", "shape": {"box": [0.5, 0.9, 0.5]}, "features": {"interest": 0.8, "dull": 0.0, "drink": 0.5}}],
    "actors": [{"id": "anna", "features": {"interest": 0.4, "drink": 1.0}, "substitute_features": {"bin": {"drink": 0.9}}}]})"));
  sim.timeline().goTo(0);
  PhysicalObject& bin = *sim.world().find("bin");
  EXPECT_EQ(bin.feature("dull"), 0.0);
  EXPECT_FALSE(bin.feature("colourful").has_value());
  Actor& anna = *sim.findActor("anna");
  EXPECT_EQ(anna.seenFeature(bin, "drink"), 0.9);   // the substitute, not the object's 0.5
  EXPECT_EQ(anna.seenFeature(bin, "interest"), 0.8);
  EXPECT_NEAR(anna.reactionProbability(bin, {"interest"}), 0.32, 1e-12);  // the thesis's 0.8 x 0.4
  EXPECT_NEAR(anna.reactionProbability(bin, {"interest", "drink"}), (0.32 + 0.9) / 2, 1e-12);
  EXPECT_EQ(anna.reactionProbability(bin, {"colourful"}), 0.0);
  // Features are editable and addable at run time.
  bin.setFeature("colourful", 0.6, 5);
  sim.timeline().goTo(5);
  EXPECT_EQ(bin.feature("colourful"), 0.6);
}

TEST(Bumps, OneEventPerContactEpisode) {
  // Anna is keyed to walk through a box and out again, twice.
  Simulation sim(sceneFrom(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 100,
    "objects": [{"id": "box", "shape": {"box": [1, 1, 1]}, "position": [0, 0, 3], "flags": ["avoid"]},
                {"id": "ghost", "shape": {"box": [1, 1, 1]}, "position": [0, 0, 1]}],
    "actors": [{"id": "anna"}]})"));
  Actor& anna = *sim.findActor("anna");
  anna.body().position.setKey(0, {0, 0, 0});
  anna.body().position.setKey(40, {0, 0, 6});
  anna.body().position.setKey(80, {0, 0, 0});
  int bumps = 0;
  for (int f = 0; f < 100; ++f) {
    sim.timeline().goTo(f);
    for (const Event& e : sim.events().events()) {
      if (e.type != EventType::Bump) continue;  // attention reports its shifts too
      EXPECT_EQ(sim.world().object(e.object).id(), "box");  // not the ghost: it is not an avoid object
      ++bumps;
    }
  }
  EXPECT_EQ(bumps, 2);
}

TEST(Simulation, SameSceneAndSeedGiveByteIdenticalDumpsHoweverScrubbed) {
  const std::string path = std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/example.json";
  auto dump = [&](bool scrub) {
    Simulation sim(loadScene(path));
    if (scrub) {
      sim.timeline().goTo(120);
      sim.timeline().goTo(30);
      sim.findActor("anna")->body().position.setKey(50, {1, 0, 1});
      sim.timeline().goTo(80);
      sim.findActor("anna")->body().position.removeKey(50);
    }
    std::string out;
    for (int f = 0; f < 150; ++f) {
      sim.timeline().goTo(f);
      out += sim.frameRecord().dump() + "\n";
    }
    return out;
  };
  const std::string a = dump(false), b = dump(false), c = dump(true);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_NE(a.find("\"ball\""), std::string::npos);
}

TEST(Simulation, DegenerateScenesRunWithoutNaN) {
  for (const char* s : {R"({"format": "geppetto-scene/1", "frames": 20})",
                        R"({"format": "geppetto-scene/1", "frames": 20, "actors": [{"id": "a"}, {"id": "b"}]})"}) {
    Simulation sim(sceneFrom(s));
    for (int f = 0; f < 20; ++f) {
      sim.timeline().goTo(f);
      const std::string d = sim.frameRecord().dump();
      EXPECT_EQ(d.find("nan"), std::string::npos);
      EXPECT_EQ(d.find("null"), std::string::npos);
    }
  }
}

TEST(Meshes, PrimitivesStandOnTheirBottomCentre) {
  auto box = makeBox({2, 1, 4});
  EXPECT_EQ(box->bboxMin, glm::vec3(-1, 0, -2));
  EXPECT_EQ(box->bboxMax, glm::vec3(1, 1, 2));
  EXPECT_EQ(box->triangles(), 12u);
  auto sphere = makeSphere(0.5f);
  EXPECT_NEAR(sphere->bboxMin.y, 0, 1e-6);
  EXPECT_NEAR(sphere->bboxMax.y, 1, 1e-6);
  auto cyl = makeCylinder(0.3f, 2);
  EXPECT_NEAR(cyl->bboxMax.y, 2, 1e-6);
  EXPECT_NEAR(cyl->bboxMax.x, 0.3, 0.01);
  EXPECT_THROW(makeBox({0, 1, 1}), Error);
  EXPECT_THROW(makeSphere(-1), Error);
}

TEST(Meshes, LoadsObjOffPlyAndGltfAndNamesABadFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "gp_mesh_test";
  fs::create_directories(dir);
  using TM = OpenMesh::TriMesh_ArrayKernelT<>;
  TM m;
  auto a = m.add_vertex({0, 2, 0}), b = m.add_vertex({2, 2, 0}), c = m.add_vertex({0, 3, 2});
  m.add_face(a, b, c);
  for (const char* ext : {".obj", ".off", ".ply"}) {
    const std::string p = (dir / (std::string("tri") + ext)).string();
    ASSERT_TRUE(OpenMesh::IO::write_mesh(m, p));
    auto mesh = loadMesh(p);
    EXPECT_EQ(mesh->triangles(), 1u) << ext;
    EXPECT_NEAR(mesh->bboxMin.y, 0, 1e-6) << ext;  // moved to stand on the ground
    EXPECT_NEAR(mesh->bboxMax.x - mesh->bboxMin.x, 2, 1e-6) << ext;
  }
  // A minimal glTF with one triangle, buffer embedded as a data URI.
  {
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::string bytes(reinterpret_cast<const char*>(pos), sizeof pos);
    static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string enc;
    int val = 0, bits = -6;
    for (unsigned char ch : bytes) {
      val = (val << 8) + ch;
      bits += 8;
      while (bits >= 0) {
        enc.push_back(b64[(val >> bits) & 0x3F]);
        bits -= 6;
      }
    }
    if (bits > -6) enc.push_back(b64[((val << 8) >> (bits + 8)) & 0x3F]);
    while (enc.size() % 4) enc.push_back('=');
    std::ofstream(dir / "tri.gltf") << R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)"
                                    << enc << R"("}], "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    auto mesh = loadMesh((dir / "tri.gltf").string());
    EXPECT_EQ(mesh->triangles(), 1u);
  }
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nf 1 2 3 garbage\n";
  try {
    loadMesh((dir / "missing.obj").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.obj"), std::string::npos);
  }
  EXPECT_THROW(loadMesh((dir / "bad.obj").string()), Error);
  EXPECT_THROW(loadMesh((dir / "tri.xyz").string()), Error);
}

}  // namespace
}  // namespace gp
