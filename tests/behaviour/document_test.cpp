// The authoring Document: every edit kind undoes and redoes to bit-identical timeline states,
// an edit at frame 100 keeps frames before it cached and unchanged, sliders write the comm they
// name within its range, and save/open round-trips the edits.
#include <gtest/gtest.h>

#include <filesystem>

#include "agents/scene/document.h"

namespace gp {
namespace {

const char* kDocumentScene = R"({"format": "geppetto-scene/1", "fps": 25, "frames": 160, "seed": 7,
  "objects": [
    {"id": "can", "shape": {"cylinder": {"radius": 0.04, "height": 0.12}}, "position": [1, 0, 2],
     "features": {"interest": 0.4}, "colour": [0.8, 0.1, 0.1]},
    {"id": "car", "shape": {"box": [1.8, 1.4, 4.2]}, "flags": ["avoid", "moving"],
     "keys": [{"time": 0, "position": [-20, 0, 10]}, {"time": 6, "position": [20, 0, 10]}]}],
  "actors": [{"id": "anna", "position": [0, 0, 0], "destinations": [[0, 0, 5]]}]})";

std::unique_ptr<Document> makeDoc() { return std::make_unique<Document>(parseSceneText(kDocumentScene, "doc.json")); }

// The timeline's state at each of `frames` (computing what is needed).
std::vector<std::vector<uint8_t>> states(Document& d, const std::vector<int>& frames) {
  std::vector<std::vector<uint8_t>> out;
  for (int f : frames) {
    d.sim().timeline().goTo(f);
    out.push_back(d.sim().timeline().captureState());
  }
  return out;
}

const std::vector<int> kProbe = {0, 1, 40, 99, 100, 101, 159};

TEST(Document, UndoAndRedoOfEveryEditKindRestoreBitIdenticalStates) {
  using Edit = std::function<void(Document&)>;
  const std::vector<std::pair<const char*, Edit>> edits = {
      {"move a resting object", [](Document& d) { d.moveObject("can", 100, {3, 0, 4}); }},
      {"move a moving object", [](Document& d) { d.moveObject("car", 100, {0, 0, 30}); }},
      {"move at a frame with a key", [](Document& d) { d.moveObject("car", 150, {5, 0, 5}); }},
      {"slider on a number", [](Document& d) { d.setComm("actors.anna.attention.look_forward", 60, 0.9); }},
      {"slider on a flag", [](Document& d) { d.setComm("objects.can.avoid", 0, 1); }},
      {"feature", [](Document& d) { d.setFeature("can", "interest", 30, 0.95); }},
      {"add a destination", [](Document& d) { d.addDestination("anna", {2, 0, 2}); }},
      {"remove a destination", [](Document& d) { d.removeDestination("anna", 0); }},
      {"a request", [](Document& d) {
         RequestDesc r;
         r.time = 2.0;
         r.target = RequestDesc::Object;
         r.object = "can";
         r.glance = 1;
         d.addRequest("anna", r);
       }},
      {"a walk", [](Document& d) { d.addWalk("anna", WalkToDesc{2.0, "can", glm::vec3(0), std::nullopt}); }},
  };
  for (const auto& [name, edit] : edits) {
    SCOPED_TRACE(name);
    auto d = makeDoc();
    const auto canKeys = d->sim().world().find("can")->position.keys().keys().size();
    const auto before = states(*d, kProbe);
    const auto scene = sceneToJson(d->scene());
    edit(*d);
    ASSERT_TRUE(d->canUndo());
    const auto after = states(*d, kProbe);
    d->undo();
    EXPECT_FALSE(d->canUndo());
    EXPECT_EQ(states(*d, kProbe), before);
    EXPECT_EQ(sceneToJson(d->scene()), scene);
    EXPECT_EQ(d->sim().world().find("can")->position.keys().keys().size(), canKeys);
    d->redo();
    EXPECT_EQ(states(*d, kProbe), after);
    d->undo();
    EXPECT_EQ(states(*d, kProbe), before);
  }
}

TEST(Document, UndoRestoresEveryKeyExactlyAfterAChainOfEdits) {
  auto d = makeDoc();
  const auto before = states(*d, kProbe);
  d->moveObject("can", 50, {2, 0, 2});
  d->moveObject("can", 50, {2.5f, 0, 2}, /*mergeWithLast=*/true);  // one drag: one command
  d->setComm("actors.anna.walking.arrive_radius", 10, 1.0);
  d->addDestination("anna", {4, 0, 4});
  d->moveObject("car", 120, {1, 0, 1});
  EXPECT_EQ(d->historySize(), 4u);
  while (d->canUndo()) d->undo();
  EXPECT_EQ(states(*d, kProbe), before);
  const auto& car = d->sim().world().find("car")->position.keys().keys();
  ASSERT_EQ(car.size(), 2u);
  EXPECT_EQ(car[0].frame, 0);
  EXPECT_EQ(car[1].frame, 150);
  EXPECT_EQ(car[1].value, glm::vec3(20, 0, 10));
  EXPECT_EQ(car[0].interp, Interp::Linear);
}

TEST(Document, DraggingARestingObjectAtFrame100KeepsEarlierFramesAndRecomputesLaterOnes) {
  auto d = makeDoc();
  Timeline& t = d->sim().timeline();
  std::vector<int> all(160);
  for (int f = 0; f < 160; ++f) all[f] = f;
  const auto before = states(*d, all);
  t.goTo(100);
  d->moveObject("can", 100, {3, 0, 7});
  EXPECT_EQ(t.validEnd(), 100);
  for (int f = 0; f < 100; ++f) ASSERT_TRUE(t.cached(f)) << f;
  t.resetStats();
  for (int f = 0; f < 100; ++f) {
    t.goTo(f);
    ASSERT_EQ(t.captureState(), before[f]) << f;
    ASSERT_EQ(*d->sim().world().find("can")->position.ptr(), glm::vec3(1, 0, 2)) << f;
  }
  EXPECT_EQ(t.stats().framesComputed, 0u);  // scrubbing before the edit runs no agent
  t.goTo(159);
  EXPECT_EQ(t.stats().firstComputed, 100);
  EXPECT_EQ(t.stats().lastComputed, 159);
  for (int f : {100, 130, 159}) {
    t.goTo(f);
    EXPECT_EQ(*d->sim().world().find("can")->position.ptr(), glm::vec3(3, 0, 7)) << f;
  }
}

TEST(Document, DraggingAMovingObjectKeepsItsEarlierPathToRounding) {
  auto d = makeDoc();
  Timeline& t = d->sim().timeline();
  std::vector<glm::vec3> path;
  for (int f = 0; f < 100; ++f) {
    t.goTo(f);
    path.push_back(*d->sim().world().find("car")->position.ptr());
  }
  t.goTo(159);
  d->moveObject("car", 100, {3, 0, 7});
  // A step key at 99 holds the car where it was; the segment before it is re-interpolated, so
  // frames may be recomputed from early on but move by float rounding only.
  EXPECT_GE(t.validEnd(), 1);
  for (int f = 0; f < 100; ++f) {
    t.goTo(f);
    const glm::vec3 p = *d->sim().world().find("car")->position.ptr();
    ASSERT_NEAR(glm::length(p - path[f]), 0.0f, 1e-4f) << f;
  }
  t.goTo(100);
  EXPECT_EQ(*d->sim().world().find("car")->position.ptr(), glm::vec3(3, 0, 7));
  t.goTo(125);  // halfway from the dragged key to the scene's key at 150
  EXPECT_NEAR(d->sim().world().find("car")->position.ptr()->x, (3 + 20) / 2.0f, 1e-4f);
}

TEST(Document, SlidersWriteTheCommTheyNameWithinItsRange) {
  auto d = makeDoc();
  const std::string path = "actors.anna.walking.arrive_radius";  // m, [0.05, 10]
  auto& c = d->sim().timeline().root().get<double>(path);
  EXPECT_DOUBLE_EQ(d->setComm(path, 20, 2.5), 2.5);
  ASSERT_TRUE(c.keys().hasKeyAt(20));
  EXPECT_DOUBLE_EQ(c.keys().at(20)->value, 2.5);
  EXPECT_DOUBLE_EQ(d->setComm(path, 30, 50.0), 10.0);  // clamped to the comm's maximum
  EXPECT_DOUBLE_EQ(c.keys().at(30)->value, 10.0);
  EXPECT_DOUBLE_EQ(d->setComm(path, 40, -3.0), 0.05);  // and minimum
  d->sim().timeline().goTo(30);
  EXPECT_DOUBLE_EQ(c.get(), 10.0);
  d->sim().timeline().goTo(35);  // between keys: interpolated
  EXPECT_NEAR(c.get(), (10.0 + 0.05) / 2, 1e-9);
  // The slider wrote only the comm it names.
  auto& other = d->sim().timeline().root().get<double>("actors.anna.attention.look_forward");
  EXPECT_EQ(other.keys().size(), 1u);
  // Features live in [0, 1].
  EXPECT_DOUBLE_EQ(d->setFeature("can", "interest", 10, 1.7), 1.0);
  d->sim().timeline().goTo(12);
  EXPECT_DOUBLE_EQ(*d->sim().world().find("can")->feature("interest"), 1.0);
  EXPECT_THROW(d->setFeature("can", "danger", 10, 0.5), Error);
  EXPECT_THROW(d->setComm("actors.anna.nonexistent", 10, 1), Error);
  EXPECT_THROW(d->setComm(path, 500, 1), Error);  // beyond the scene
  EXPECT_THROW(d->setComm("objects.can.position", 10, 1), Error);  // not a number
  // Undo takes each slider step back, in order.
  d->undo();  // the feature
  d->undo();  // the key at 40
  EXPECT_FALSE(c.keys().hasKeyAt(40));
  EXPECT_TRUE(c.keys().hasKeyAt(30));
  d->undo();
  EXPECT_FALSE(c.keys().hasKeyAt(30));
  EXPECT_TRUE(c.keys().hasKeyAt(20));
}

TEST(Document, SaveWritesTheSceneAndASidecarThatOpenReadsBack) {
  const auto dir = std::filesystem::temp_directory_path() / ("gp_doc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "scene.json").string();
  std::vector<std::vector<uint8_t>> edited;
  {
    Document d(parseSceneText(kDocumentScene, "doc.json"), path);
    d.moveObject("can", 80, {1, 0, -2});
    d.setComm("actors.anna.attention.look_forward", 40, 0.2);
    d.addDestination("anna", {3, 0, 3});
    d.save();
    edited = states(d, kProbe);
  }
  ASSERT_TRUE(std::filesystem::exists(Document::sidecarPath(path)));
  auto back = Document::open(path);
  EXPECT_EQ(back->scene().actors[0].destinations.size(), 2u);
  EXPECT_EQ(states(*back, kProbe), edited);
  EXPECT_FALSE(back->canUndo());  // the sidecar's edits are the starting point
  std::filesystem::remove_all(dir);
}

TEST(Document, ComputeSliceComputesTheLookedAtFrameFirstThenAhead) {
  auto d = makeDoc();
  EXPECT_EQ(d->framesReady(), 0);
  int n = 0;
  while (d->framesReady() <= 60 && n < 1000) n += d->computeSlice(60, 0.0);  // one frame per call
  EXPECT_EQ(d->framesReady(), 61);
  EXPECT_EQ(d->sim().timeline().frame(), 60);
  while (d->framesReady() < 160) d->computeSlice(60, 1.0);
  EXPECT_EQ(d->sim().timeline().frame(), 60);  // computing ahead leaves the shown frame loaded
  EXPECT_EQ(d->computeSlice(60, 1.0), 0);
}

}  // namespace
}  // namespace gp
