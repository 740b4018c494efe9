// Scene files (issue 3): the shipped scenes load, saving and loading again gives the same scene,
// every kind of bad input is refused with the file, the JSON path and the reason, and a failed
// save leaves the previous file as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "comms/error.h"
#include "world/scene_file.h"
#include "world/scene_params.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using json = nlohmann::json;
using gp::parseScene;

namespace {

const fs::path kScenes = fs::path(GEPPETTO_SOURCE_DIR) / "assets" / "scenes";

using gp::test::TempDir;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A small valid scene: every bad-input test starts from it and breaks one thing.
json baseDoc() {
  return json::parse(R"({
    "format": "geppetto-scene/1", "fps": 25, "frames": 500, "seed": 7,
    "objects": [
      {"id": "bin", "shape": {"box": [0.5, 0.9, 0.5]}, "position": [2, 0, 6], "flags": ["avoid"],
       "features": {"interest": 0.2}},
      {"id": "post", "shape": {"cylinder": {"radius": 0.2, "height": 1.2}}, "position": [-2, 0, 8]},
      {"id": "ball", "shape": {"sphere": 0.11},
       "ballistic": {"launch_time": 1.0, "from": [0, 1.5, 30], "speed": 22, "elevation": 50, "azimuth": 180}},
      {"id": "car", "shape": {"box": [1.8, 1.4, 4.2]}, "flags": ["avoid", "moving"],
       "keys": [{"time": 0, "position": [-20, 0, 10]}, {"time": 6, "position": [20, 0, 10], "yaw": 10}]}
    ],
    "actors": [
      {"id": "anna", "destinations": [[0, 0, 20]], "attention": {"look_forward": 0.5},
       "requests": [{"time": 2, "kind": "monitor", "object": "car", "interval": 2.0}],
       "competences": [{"time": 1, "file": "motions/competences/drink.json", "contacts": {"can": "bin"}}]},
      {"id": "bob", "position": [0, 0, 20], "yaw": 180}
    ]
  })");
}

// The message parseScene gives for `doc`, or "" when it loads.
std::string errorOf(const json& doc) {
  try {
    parseScene(doc, "scene.json");
  } catch (const gp::Error& e) {
    return e.what();
  }
  return "";
}

std::string errorOfText(const std::string& text) {
  try {
    gp::parseSceneText(text, "scene.json");
  } catch (const gp::Error& e) {
    return e.what();
  }
  return "";
}

std::string errorAfter(const std::function<void(json&)>& breakIt) {
  json doc = baseDoc();
  breakIt(doc);
  return errorOf(doc);
}

}  // namespace

TEST(SceneFile, BaseDocumentIsValid) { EXPECT_EQ(errorOf(baseDoc()), ""); }

TEST(SceneFile, IssueExampleLoadsWithItsValues) {
  const gp::SceneDescription s = gp::loadScene((kScenes / "example.json").string());
  EXPECT_EQ(s.fps, 25);
  EXPECT_EQ(s.frames, 500);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_DOUBLE_EQ(s.length(), 20.0);
  ASSERT_EQ(s.objects.size(), 4u);
  const auto& bin = s.objects[0];
  EXPECT_EQ(bin.id, "bin");
  EXPECT_EQ(bin.shape.kind, gp::ShapeDesc::Box);
  EXPECT_EQ(bin.shape.box, glm::vec3(0.5f, 0.9f, 0.5f));
  EXPECT_EQ(bin.position, glm::vec3(2, 0, 6));
  EXPECT_EQ(bin.flags, std::vector<std::string>{"avoid"});
  EXPECT_DOUBLE_EQ(bin.features.at("interest"), 0.2);
  EXPECT_EQ(s.objects[1].shape.kind, gp::ShapeDesc::Mesh);
  EXPECT_EQ(s.objects[1].shape.mesh, "assets/meshes/wall.obj");
  const auto& car = s.objects[2];
  ASSERT_EQ(car.keys.size(), 2u);
  EXPECT_EQ(car.keys[1].time, 6);
  EXPECT_EQ(*car.keys[1].position, glm::vec3(20, 0, 10));
  EXPECT_FALSE(car.keys[1].yaw.has_value());
  const auto& ball = s.objects[3];
  ASSERT_TRUE(ball.ballistic.has_value());
  EXPECT_EQ(ball.ballistic->azimuth, 180);
  EXPECT_EQ(ball.ballistic->elevation, 50);
  EXPECT_EQ(ball.ballistic->speed, 22);
  EXPECT_EQ(ball.position, ball.ballistic->from);  // it rests where it is launched from
  ASSERT_EQ(s.actors.size(), 1u);
  const auto& anna = s.actors[0];
  EXPECT_EQ(anna.walk, "motions/walk.bvh");
  ASSERT_EQ(anna.destinations.size(), 1u);
  EXPECT_EQ(anna.destinations[0], glm::vec3(0, 0, 20));
  EXPECT_DOUBLE_EQ(anna.attention.at("look_forward").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(anna.walking.at("max_step_height").get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(anna.substitute_features.at("bin").at("interest"), 0.9);
  ASSERT_EQ(anna.requests.size(), 1u);
  EXPECT_EQ(anna.requests[0].kind, gp::RequestDesc::Monitor);
  EXPECT_EQ(anna.requests[0].target, gp::RequestDesc::Object);
  EXPECT_EQ(anna.requests[0].object, "car");
  EXPECT_EQ(*anna.requests[0].interval, 2.0);
  EXPECT_EQ(anna.requests[0].glance, -1);  // documented default: don't care
  EXPECT_EQ(fs::path(s.sourcePath), fs::absolute(kScenes));
}

TEST(SceneFile, EveryShippedSceneLoadsAndRoundTrips) {
  TempDir tmp;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kScenes)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    ++n;
    const gp::SceneDescription a = gp::loadScene(entry.path().string());
    const fs::path copy = tmp.path / entry.path().filename();
    gp::saveScene(a, copy.string());
    const gp::SceneDescription b = gp::loadScene(copy.string());
    EXPECT_EQ(gp::sceneToJson(a), gp::sceneToJson(b));
    // And the canonical text is stable: saving the reloaded scene writes the same bytes.
    const fs::path again = tmp.path / ("again_" + entry.path().filename().string());
    gp::saveScene(b, again.string());
    EXPECT_EQ(readFile(copy), readFile(again));
  }
  EXPECT_GE(n, 2);  // example.json and street.json at least
}

TEST(SceneFile, StreetSceneHasItsCast) {
  const gp::SceneDescription s = gp::loadScene((kScenes / "street.json").string());
  std::set<std::string> ids;
  for (const auto& o : s.objects) ids.insert(o.id);
  for (const char* id : {"rubbish_bin", "post_box", "umbrella", "car", "building"}) EXPECT_TRUE(ids.count(id)) << id;
  EXPECT_GE(s.actors.size(), 1u);
  EXPECT_FALSE(s.description.empty());
}

TEST(SceneFile, EveryFieldSurvivesSaveAndLoad) {
  json doc = baseDoc();
  doc["description"] = "all the blocks";
  doc["seed"] = 18446744073709551615ull;  // the largest seed
  doc["objects"][0]["velocity"] = {0.5, 0, -1.25};
  doc["objects"][0].erase("flags");
  doc["objects"][0]["flags"] = {"avoid", "occluding", "person", "moving"};
  doc["objects"][0]["colour"] = {0.1, 0.2, 0.3};
  doc["objects"][0]["yaw"] = -33.3;
  doc["objects"][1]["shape"] = {{"mesh", "assets/meshes/wall.obj"}};
  doc["objects"][2]["ballistic"]["drag"] = 0.005;
  doc["actors"][0]["walk"] = "motions/other.bvh";
  doc["actors"][0]["attention"] = {{"look_forward", 0.1}, {"keep_head_still", true},
                                   {"default_direction", {0.2, -0.1, 1}}, {"look_around_failures", 15}};
  doc["actors"][0]["walking"] = {{"max_step_height", 0.3}, {"planner", true}};
  doc["actors"][0]["features"] = {{"step_over", 0.7}};
  doc["actors"][0]["substitute_features"] = {{"bin", {{"interest", 0.9}}}, {"bob", {{"interest", 0.1}}}};
  doc["actors"][0]["requests"] = json::parse(R"([
    {"time": 0, "kind": "immediate", "location": [1, 2, 3], "glance": 1, "move_eyes": 0, "min_distance": -1.5},
    {"time": 1, "kind": "monitor", "object": "bob", "interval": 3, "next_look_time": 4, "max_looks": 5},
    {"time": 2, "kind": "purge", "object": "bob"},
    {"time": 3, "kind": "purge"},
    {"time": 4, "kind": "search", "feature": "interest"},
    {"time": 5, "kind": "immediate", "local": [0, -1, 1]}
  ])");
  doc["actors"][0]["play"] = json::parse(R"([{"time": 0.5, "motion": "motions/drink.bvh", "loop": true, "rig": "cmu"},
                                             {"motion": "motions/catch.bvh"}])");
  doc["actors"][0]["competences"] = json::parse(R"([{"time": 1, "file": "motions/competences/drink.json",
      "contacts": {"can": "bin", "friend": "bob", "spot": [1, 0.8, 2], "target": "search", "ball": "react"},
      "params": {"drinking": {"keep_head_still": 1}},
      "contact_params": {"reaching": {"can": {"immediate_probability": 0.25}}}}])");
  doc["cameras"] = json::parse(R"([{"name": "side", "position": [5, 2, 0], "target": [0, 1, 0], "fov_deg": 35},
                                   {"name": "top", "position": [0, 20, 0.1], "target": [0, 0, 0]}])");
  const gp::SceneDescription a = parseScene(doc, "scene.json");
  ASSERT_EQ(a.actors[0].competences[0].contacts.size(), 5u);
  EXPECT_TRUE(std::holds_alternative<gp::ContactSearch>(a.actors[0].competences[0].contacts.at("target")));
  EXPECT_TRUE(std::holds_alternative<gp::ContactReact>(a.actors[0].competences[0].contacts.at("ball")));
  EXPECT_EQ(std::get<glm::vec3>(a.actors[0].competences[0].contacts.at("spot")), glm::vec3(1, 0.8f, 2));
  EXPECT_EQ(a.actors[0].competences[0].params.at("drinking").at("keep_head_still"), 1.0);
  EXPECT_EQ(a.actors[0].competences[0].contactParams.at("reaching").at("can").at("immediate_probability"), 0.25);
  EXPECT_EQ(a.actors[0].requests[3].target, gp::RequestDesc::None);
  EXPECT_EQ(a.actors[0].requests[4].feature, "interest");
  EXPECT_EQ(a.seed, 18446744073709551615ull);
  EXPECT_EQ(a.cameras[1].fov_deg, 50);  // documented default

  TempDir tmp;
  const std::string path = (tmp.path / "all.json").string();
  gp::saveScene(a, path);
  const gp::SceneDescription b = gp::loadScene(path);
  EXPECT_EQ(gp::sceneToJson(a), gp::sceneToJson(b));
  // Spot checks on the reloaded description itself, not only its JSON.
  EXPECT_EQ(b.objects[0].velocity, glm::vec3(0.5f, 0, -1.25f));
  EXPECT_EQ(b.objects[0].yaw, -33.3);
  EXPECT_EQ(b.objects[2].ballistic->drag, 0.005);
  EXPECT_EQ(b.actors[0].requests[1].max_looks, 5);
  EXPECT_EQ(b.actors[0].competences[0], a.actors[0].competences[0]);  // user parameter values survive the round trip
  EXPECT_EQ(b.actors[0].requests[0].min_distance, -1.5);
  EXPECT_EQ(b.actors[0].play[0].rig, "cmu");
  EXPECT_TRUE(b.actors[0].play[0].loop);
  EXPECT_EQ(b.actors[0].attention.at("keep_head_still"), true);
}

TEST(SceneFile, ParameterBlocksAreNormalisedToTheirKinds) {
  json doc = baseDoc();
  doc["actors"][0]["attention"] = {{"look_forward", 1}, {"look_around_failures", 20.0}};
  const auto s = parseScene(doc, "scene.json");
  EXPECT_TRUE(s.actors[0].attention.at("look_forward").is_number_float());
  EXPECT_TRUE(s.actors[0].attention.at("look_around_failures").is_number_integer());
}

TEST(SceneFile, ParameterTablesAreConsistent) {
  for (auto table : {gp::attentionParams(), gp::walkingParams()}) {
    std::set<std::string> names;
    for (const auto& p : table) {
      SCOPED_TRACE(p.name);
      EXPECT_TRUE(names.insert(p.name).second);
      EXPECT_LE(p.min, p.max);
      if (p.kind != gp::ParamKind::Direction) {
        EXPECT_GE(p.def, p.min);
        EXPECT_LE(p.def, p.max);
      }
      EXPECT_NE(std::string(p.doc), "");
    }
  }
  EXPECT_DOUBLE_EQ(gp::findParam(gp::walkingParams(), "max_step_height")->def, 0.4);  // thesis 6.4.1
  EXPECT_EQ(gp::findParam(gp::attentionParams(), "no_such_thing"), nullptr);
}

// Each bad input: the message names the file, the JSON path and the reason.
struct BadCase {
  const char* what;
  std::function<void(json&)> breakIt;
  const char* expected;  // substrings, separated by '|'
};

TEST(SceneFile, BadInputsAreRefusedWithFilePathAndReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadCase> cases = {
      {"zero-size box", [](json& d) { d["objects"][3]["shape"]["box"] = {1.8, 0, 4.2}; },
       "scene.json: objects[3].shape.box: expected an array of 3 positive numbers"},
      {"box of two", [](json& d) { d["objects"][0]["shape"]["box"] = {1, 1}; }, "objects[0].shape.box: expected an array of 3"},
      {"negative radius", [](json& d) { d["objects"][2]["shape"]["sphere"] = -0.1; },
       "scene.json: objects[2].shape.sphere: expected a number greater than 0"},
      {"negative cylinder radius", [](json& d) { d["objects"][1]["shape"]["cylinder"]["radius"] = -1; },
       "objects[1].shape.cylinder.radius: expected a number greater than 0"},
      {"cylinder without height", [](json& d) { d["objects"][1]["shape"]["cylinder"].erase("height"); },
       "objects[1].shape.cylinder.height: missing"},
      {"two shapes", [](json& d) { d["objects"][0]["shape"]["sphere"] = 1; }, "objects[0].shape: expected exactly one of"},
      {"empty mesh path", [](json& d) { d["objects"][0]["shape"] = {{"mesh", ""}}; }, "objects[0].shape.mesh: expected a non-empty string"},
      {"NaN position", [&](json& d) { d["objects"][0]["position"][1] = nan; }, "scene.json: objects[0].position: |not finite"},
      {"infinite yaw", [&](json& d) { d["actors"][1]["yaw"] = inf; }, "actors[1].yaw: expected a finite number"},
      {"position out of range", [](json& d) { d["objects"][0]["position"][0] = 1e9; }, "objects[0].position: element 0"},
      {"string as number", [](json& d) { d["fps"] = "25"; }, "scene.json: fps: expected a number"},
      {"zero fps", [](json& d) { d["fps"] = 0; }, "fps: expected a number greater than 0"},
      {"zero frames", [](json& d) { d["frames"] = 0; }, "frames: expected a whole number in [1, "},
      {"fractional frames", [](json& d) { d["frames"] = 10.5; }, "frames: expected a whole number"},
      {"negative seed", [](json& d) { d["seed"] = -1; }, "seed: expected a whole number"},
      {"missing format", [](json& d) { d.erase("format"); }, "scene.json: format: missing"},
      {"wrong format", [](json& d) { d["format"] = "geppetto-scene/9"; }, "format: unknown format 'geppetto-scene/9'"},
      {"duplicate object ids", [](json& d) { d["objects"][1]["id"] = "bin"; },
       "scene.json: objects[1].id: duplicate id 'bin' (first given at objects[0].id)"},
      {"actor id used by an object", [](json& d) { d["actors"][1]["id"] = "car"; },
       "actors[1].id: duplicate id 'car' (first given at objects[3].id)"},
      {"id with a dot", [](json& d) { d["objects"][0]["id"] = "bin.1"; }, "objects[0].id: id 'bin.1' contains '.'"},
      {"id with a space", [](json& d) { d["objects"][0]["id"] = "rubbish bin"; }, "objects[0].id: id 'rubbish bin' may contain only"},
      {"reserved id", [](json& d) { d["objects"][0]["id"] = "search"; }, "objects[0].id: 'search' is reserved"},
      {"missing id", [](json& d) { d["objects"][0].erase("id"); }, "objects[0].id: missing"},
      {"dangling request", [](json& d) { d["actors"][0]["requests"][0]["object"] = "lorry"; },
       "scene.json: actors[0].requests[0].object: no object or actor has the id 'lorry'"},
      {"dangling contact", [](json& d) { d["actors"][0]["competences"][0]["contacts"]["can"] = "can1"; },
       "actors[0].competences[0].contacts.can: no object or actor has the id 'can1'"},
      {"dangling substitute", [](json& d) { d["actors"][0]["substitute_features"] = {{"bim", {{"interest", 1}}}}; },
       "actors[0].substitute_features.bim: no object or actor has the id 'bim'; did you mean 'bin'?"},
      {"actor looks at itself", [](json& d) { d["actors"][0]["requests"][0]["object"] = "anna"; },
       "actors[0].requests[0].object: actor 'anna' refers to itself"},
      {"bad flag", [](json& d) { d["objects"][0]["flags"] = {"avoids"}; },
       "objects[0].flags[0]: unknown flag 'avoids'; did you mean 'avoid'?"},
      {"repeated flag", [](json& d) { d["objects"][0]["flags"] = {"avoid", "avoid"}; }, "objects[0].flags[1]: flag 'avoid' given twice"},
      {"feature above 1", [](json& d) { d["objects"][0]["features"]["interest"] = 1.5; },
       "objects[0].features.interest: expected a number in [0, 1], got 1.5"},
      {"key beyond the scene", [](json& d) { d["objects"][3]["keys"][1]["time"] = 30; },
       "objects[3].keys[1].time: time 30 s is beyond the scene's length of 20 s"},
      {"key times out of order", [](json& d) { d["objects"][3]["keys"][1]["time"] = 0; }, "objects[3].keys[1].time: key times must increase"},
      {"empty key", [](json& d) { d["objects"][3]["keys"][1] = {{"time", 3}}; }, "objects[3].keys[1]: a key needs a 'position' or a 'yaw'"},
      {"negative time", [](json& d) { d["actors"][0]["requests"][0]["time"] = -1; }, "actors[0].requests[0].time: time -1 s is before"},
      {"interval beyond the scene", [](json& d) { d["actors"][0]["requests"][0]["interval"] = 100; },
       "actors[0].requests[0].interval: duration 100 s is longer than the scene's length of 20 s"},
      {"zero interval", [](json& d) { d["actors"][0]["requests"][0]["interval"] = 0; }, "actors[0].requests[0].interval: expected a duration greater than 0"},
      {"launch beyond the scene", [](json& d) { d["objects"][2]["ballistic"]["launch_time"] = 21; },
       "objects[2].ballistic.launch_time: time 21 s is beyond"},
      {"competence beyond the scene", [](json& d) { d["actors"][0]["competences"][0]["time"] = 25; },
       "actors[0].competences[0].time: time 25 s is beyond"},
      {"competence parameter not a number",
       [](json& d) { d["actors"][0]["competences"][0]["params"] = {{"drinking", {{"keep_head_still", "yes"}}}}; },
       "actors[0].competences[0].params.drinking.keep_head_still: expected a number"},
      {"play beyond the scene", [](json& d) { d["actors"][1]["play"] = {{{"time", 20.5}, {"motion", "m.bvh"}}}; },
       "actors[1].play[0].time: time 20.5 s is beyond"},
      {"elevation out of range", [](json& d) { d["objects"][2]["ballistic"]["elevation"] = 95; },
       "objects[2].ballistic.elevation: expected a number in [-90, 90], got 95"},
      {"negative drag", [](json& d) { d["objects"][2]["ballistic"]["drag"] = -0.1; }, "objects[2].ballistic.drag: expected a number in [0, 1]"},
      {"ballistic with a position", [](json& d) { d["objects"][2]["position"] = {0, 0, 0}; }, "objects[2].position: a ballistic object starts at ballistic.from"},
      {"velocity and keys", [](json& d) { d["objects"][3]["velocity"] = {1, 0, 0}; }, "objects[3]: 'velocity', 'keys' and 'ballistic' exclude each other"},
      {"unknown key", [](json& d) { d["objects"][0]["postion"] = {0, 0, 0}; },
       "scene.json: objects[0].postion: unknown key 'postion'; did you mean 'position'?"},
      {"unknown top-level key", [](json& d) { d["actor"] = json::array(); }, "scene.json: actor: unknown key 'actor'; did you mean 'actors'?"},
      {"unknown key far from any", [](json& d) { d["objects"][1]["shape"]["cylinder"]["zzzzzz"] = 1; },
       "objects[1].shape.cylinder.zzzzzz: unknown key 'zzzzzz'; expected one of 'radius', 'height'"},
      {"unknown attention parameter", [](json& d) { d["actors"][0]["attention"] = {{"look_forwards", 0.5}}; },
       "actors[0].attention.look_forwards: unknown parameter 'look_forwards'; did you mean 'look_forward'?"},
      {"attention parameter out of range", [](json& d) { d["actors"][0]["attention"] = {{"look_forward", 1.5}}; },
       "actors[0].attention.look_forward: expected a number in [0, 1], got 1.5"},
      {"flag parameter of the wrong type", [](json& d) { d["actors"][0]["attention"] = {{"keep_head_still", 1}}; },
       "actors[0].attention.keep_head_still: expected true or false"},
      {"zero default direction", [](json& d) { d["actors"][0]["attention"] = {{"default_direction", {0, 0, 0}}}; },
       "actors[0].attention.default_direction: a direction may not be zero"},
      {"step height beyond the thesis's range", [](json& d) { d["actors"][0]["walking"] = {{"max_step_height", 0.6}}; },
       "actors[0].walking.max_step_height: expected a number in [0.2, 0.5], got 0.6"},
      {"stop after safe", [](json& d) { d["actors"][0]["walking"] = {{"stop_ttc", 5}}; },
       "actors[0].walking.stop_ttc: stop_ttc (5 s) may not exceed safe_ttc (3 s)"},
      {"unknown request kind", [](json& d) { d["actors"][0]["requests"][0]["kind"] = "monitr"; },
       "actors[0].requests[0].kind: unknown request kind 'monitr'; did you mean 'monitor'?"},
      {"monitor without interval", [](json& d) { d["actors"][0]["requests"][0].erase("interval"); }, "actors[0].requests[0].interval: missing"},
      {"immediate without a target", [](json& d) { d["actors"][0]["requests"] = {{{"kind", "immediate"}}}; },
       "actors[0].requests[0]: an immediate request needs a target"},
      {"two targets", [](json& d) { d["actors"][0]["requests"][0]["location"] = {1, 2, 3}; }, "actors[0].requests[0]: 'object', 'location' and 'local' exclude"},
      {"search without a feature", [](json& d) { d["actors"][0]["requests"] = {{{"kind", "search"}}}; },
       "actors[0].requests[0].feature: missing: a search request needs"},
      {"glance out of range", [](json& d) { d["actors"][0]["requests"][0]["glance"] = 2; }, "actors[0].requests[0].glance: expected a whole number in [-1, 1]"},
      {"max looks on an immediate", [](json& d) { d["actors"][0]["requests"] = {{{"kind", "immediate"}, {"object", "bin"}, {"max_looks", 2}}}; },
       "actors[0].requests[0].max_looks: only a monitor request takes 'max_looks'"},
      {"bad contact value", [](json& d) { d["actors"][0]["competences"][0]["contacts"]["can"] = 3; },
       "actors[0].competences[0].contacts.can: expected an object or actor id, a position"},
      {"camera looking at itself", [](json& d) { d["cameras"] = {{{"name", "c"}, {"position", {1, 1, 1}}, {"target", {1, 1, 1}}}}; },
       "cameras[0].target: the target is at the camera's position"},
      {"duplicate camera", [](json& d) {
         d["cameras"] = {{{"name", "c"}, {"position", {1, 1, 1}}, {"target", {0, 1, 1}}}, {{"name", "c"}, {"position", {1, 1, 1}}, {"target", {0, 1, 1}}}};
       }, "cameras[1].name: duplicate camera name 'c'"},
      {"objects not a list", [](json& d) { d["objects"] = json::object(); }, "scene.json: objects: expected an array, got an object"},
      {"long id", [](json& d) { d["objects"][0]["id"] = std::string(65, 'a'); }, "objects[0].id: id of 65 bytes is longer than the limit max_id_length = 64"},
      {"too many actors", [](json& d) { d["actors"] = json(std::vector<json>(gp::SceneLimits::maxActors + 1)); },
       "scene.json: actors: 100001 entries exceed the limit max_actors = 100000"},
      {"too many keys", [](json& d) { d["objects"][3]["keys"] = json(std::vector<json>(gp::SceneLimits::maxKeys + 1)); },
       "objects[3].keys: 1000001 entries exceed the limit max_keys = 1000000"},
      {"nested too deep", [](json& d) {
         json deep = 1;
         for (int i = 0; i < 40; ++i) deep = json::array({deep});
         d["objects"][0]["features"] = deep;
       }, "scene.json: nesting deeper than the limit max_nesting_depth = 32"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string msg = errorAfter(c.breakIt);
    ASSERT_NE(msg, "") << "accepted";
    std::stringstream parts(c.expected);
    std::string part;
    while (std::getline(parts, part, '|')) EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nwanted: " << part;
  }
}

TEST(SceneFile, JsonSyntaxErrorsGiveLineAndColumn) {
  const std::string msg = errorOfText("{\n  \"format\": \"geppetto-scene/1\",\n  \"fps\": 25,,\n}\n");
  EXPECT_NE(msg.find("scene.json: line 3, column 13:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("syntax error"), std::string::npos) << msg;
  // NaN is not JSON; an overflowing literal is refused where it stands.
  EXPECT_NE(errorOfText(R"({"format": "geppetto-scene/1", "fps": NaN})").find("scene.json: line 1"), std::string::npos);
  const std::string overflow = errorOfText(R"({"format": "geppetto-scene/1", "fps": 1e999})");
  EXPECT_NE(overflow.find("scene.json: line 1, column 39: number 1e999 is out of range"), std::string::npos) << overflow;
}

TEST(SceneFile, TextLimitsAreCheckedBeforeParsing) {
  std::string deep = R"({"format": "geppetto-scene/1", "description": )" + std::string(100, '[') + std::string(100, ']') + "}";
  EXPECT_NE(errorOfText(deep).find("scene.json: line 1, column 78: nesting deeper than the limit max_nesting_depth = 32"), std::string::npos)
      << errorOfText(deep);
  const std::string longString = "{\n\"format\": \"geppetto-scene/1\", \"description\": \"" + std::string(5000, 'x') + "\"}";
  EXPECT_NE(errorOfText(longString).find("scene.json: line 2, column 46: string of 5000 bytes is longer than the limit max_string_length"),
            std::string::npos)
      << errorOfText(longString);
  const std::string dup = "{\"format\": \"geppetto-scene/1\",\n \"fps\": 25, \"fps\": 30}";
  EXPECT_NE(errorOfText(dup).find("scene.json: line 2, column 13: key 'fps' given twice"), std::string::npos) << errorOfText(dup);
}

TEST(SceneFile, FileSizeLimitIsCheckedBeforeReading) {
  TempDir tmp;
  const fs::path big = tmp.path / "big.json";
  writeFile(big, "{}");
  fs::resize_file(big, gp::SceneLimits::maxFileBytes + 1);  // sparse: takes no disk
  try {
    gp::loadScene(big.string());
    FAIL() << "accepted";
  } catch (const gp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("big.json: 268435457 bytes exceed the limit max_file_bytes"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, MissingFileNamesTheFile) {
  try {
    gp::loadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const gp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json: cannot read"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, ErrorsFromAFileNameTheFile) {
  TempDir tmp;
  const fs::path p = tmp.path / "broken.json";
  json doc = baseDoc();
  doc["objects"][3]["shape"]["box"] = {1, -1, 1};
  writeFile(p, doc.dump(2));
  try {
    gp::loadScene(p.string());
    FAIL();
  } catch (const gp::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p.string() + ": objects[3].shape.box: expected an array of 3 positive numbers", 0), 0u) << e.what();
  }
}

// ---- atomic save ----

namespace {
gp::SceneDescription bigScene(int objects) {
  gp::SceneDescription s = parseScene(baseDoc(), "scene.json");
  for (int i = 0; i < objects; ++i) {
    gp::ObjectDesc o;
    o.id = "box" + std::to_string(i);
    o.position = glm::vec3(i, 0, 0);
    s.objects.push_back(o);
  }
  return s;
}
size_t countFiles(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}
}  // namespace

TEST(SceneSave, AFailedWriteLeavesThePreviousFileIntact) {
  TempDir tmp;
  const fs::path p = tmp.path / "scene.json";
  gp::saveScene(parseScene(baseDoc(), "scene.json"), p.string());
  const std::string before = readFile(p);
  // A full disk, simulated by a file-size limit: writes beyond it fail with EFBIG.
  struct rlimit old {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto oldHandler = signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = before.size() + 100;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string msg;
  try {
    gp::saveScene(bigScene(200), p.string());
  } catch (const gp::Error& e) {
    msg = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, oldHandler);
  EXPECT_NE(msg.find(p.string() + ": could not save (writing the temporary file failed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the previous file is unchanged"), std::string::npos) << msg;
  EXPECT_EQ(readFile(p), before);
  EXPECT_EQ(countFiles(tmp.path), 1u);  // no temporary file left behind
  // And with room again, the save goes through.
  gp::saveScene(bigScene(200), p.string());
  EXPECT_EQ(gp::loadScene(p.string()).objects.size(), 204u);
}

TEST(SceneSave, UnwritableFolderLeavesThePreviousFileIntact) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
  TempDir tmp;
  const fs::path p = tmp.path / "scene.json";
  gp::saveScene(parseScene(baseDoc(), "scene.json"), p.string());
  const std::string before = readFile(p);
  fs::permissions(tmp.path, fs::perms::owner_read | fs::perms::owner_exec);
  try {
    gp::saveScene(bigScene(3), p.string());
    ADD_FAILURE() << "saved into a read-only folder";
  } catch (const gp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("the previous file is unchanged"), std::string::npos) << e.what();
  }
  fs::permissions(tmp.path, fs::perms::owner_all);
  EXPECT_EQ(readFile(p), before);
}

TEST(SceneSave, TargetThatCannotBeReplacedIsReported) {
  TempDir tmp;
  const fs::path p = tmp.path / "scene.json";
  fs::create_directory(p);  // a folder where the file should go: rename cannot replace it
  fs::create_directory(p / "keep");
  try {
    gp::saveScene(parseScene(baseDoc(), "scene.json"), p.string());
    ADD_FAILURE() << "replaced a folder";
  } catch (const gp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("could not save (replacing the file failed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(p / "keep"));
  EXPECT_EQ(countFiles(tmp.path), 1u);
  EXPECT_THROW(gp::saveScene(parseScene(baseDoc(), "scene.json"), (tmp.path / "no" / "such" / "x.json").string()), gp::Error);
}

TEST(SceneSave, AnInvalidDescriptionIsNotWritten) {
  TempDir tmp;
  const fs::path p = tmp.path / "scene.json";
  gp::saveScene(parseScene(baseDoc(), "scene.json"), p.string());
  const std::string before = readFile(p);
  gp::SceneDescription bad = parseScene(baseDoc(), "scene.json");
  bad.objects[0].position.x = std::numeric_limits<float>::quiet_NaN();
  bad.objects[1].id = "bin";
  try {
    gp::saveScene(bad, p.string());
    ADD_FAILURE() << "saved a scene that cannot load";
  } catch (const gp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("objects[0].position"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readFile(p), before);
}

TEST(SceneSave, KeepsThePermissionsOfTheFileItReplaces) {
  TempDir tmp;
  const fs::path p = tmp.path / "scene.json";
  writeFile(p, "old");
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  gp::saveScene(parseScene(baseDoc(), "scene.json"), p.string());
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(SceneFile, AssetPathsResolveAgainstTheSceneThenTheRepository) {
  TempDir tmp;
  fs::create_directories(tmp.path / "motions");
  writeFile(tmp.path / "motions" / "walk.bvh", "local");
  gp::SceneDescription s;
  s.sourcePath = tmp.path.string();
  EXPECT_EQ(fs::path(gp::resolveAssetPath(s, "motions/walk.bvh")), tmp.path / "motions" / "walk.bvh");
  EXPECT_EQ(fs::path(gp::resolveAssetPath(s, "assets/scenes/street.json")),
            fs::path(GEPPETTO_SOURCE_DIR) / "assets" / "scenes" / "street.json");
  EXPECT_EQ(fs::path(gp::resolveAssetPath(s, "nowhere/x.obj")), tmp.path / "nowhere" / "x.obj");
  EXPECT_EQ(gp::resolveAssetPath(s, "/abs/x.obj"), "/abs/x.obj");
}

TEST(SceneFile, DocumentationListsEveryParameter) {
  const std::string doc = readFile(fs::path(GEPPETTO_SOURCE_DIR) / "docs" / "scene-format.md");
  ASSERT_FALSE(doc.empty());
  for (auto table : {gp::attentionParams(), gp::walkingParams()})
    for (const auto& p : table) EXPECT_NE(doc.find("| `" + std::string(p.name) + "` |"), std::string::npos) << p.name;
}
