#pragma once
// Scene files (issue 3): the JSON description of a world, its actors and cameras, as plain data.
// Loading validates everything (types, ranges, references, limits) so that whatever builds the
// World and the simulation from a SceneDescription never sees a bad value; the format is written
// up in docs/scene-format.md.
//
// Conventions everywhere: metres, seconds, degrees; y up; right-handed; an actor's forward is +z.
// A positive yaw turns about +y from +z towards +x. Times are seconds from the scene's start
// (converted to frames with `fps` by the consumer).
#include <cstdint>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace gp {

// The shape of an object. Its bounding box (and so its position, the centre of the bottom of the
// box) comes from this shape; a mesh is only named here and loaded by the World.
struct ShapeDesc {
  enum Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Box;
  glm::vec3 box{1.0f};      // m, (width x, height y, depth z), each > 0; Box only
  double radius = 0.5;      // m, > 0; Cylinder and Sphere
  double height = 1.0;      // m, > 0; Cylinder only
  std::string mesh;         // path as written in the file (see resolveAssetPath); Mesh only
};

// One key of a keyframed object: at `time` the object is at `position` and/or turned by `yaw`.
// Between keys the World interpolates; a key gives at least one of the two.
struct ObjectKeyDesc {
  double time = 0;                     // s, in [0, scene length]; strictly increasing along keys
  std::optional<glm::vec3> position;   // m, the point the object stands on
  std::optional<double> yaw;           // deg, in [-360, 360]
};

// A thrown object (3.5.2): it rests at `from` until `launch_time`, then flies from there with
// speed `speed` at `elevation` above the horizontal and `azimuth` about +y (from +z towards +x),
// under gravity and the drag a = -drag |V| V.
struct BallisticDesc {
  double launch_time = 0;   // s, in [0, scene length]
  glm::vec3 from{0.0f};     // m, the point the object stands on at launch
  double speed = 0;         // m/s, in [0, 1000]
  double elevation = 0;     // deg, in [-90, 90], up from the horizontal
  double azimuth = 0;       // deg, in [-360, 360], from +z towards +x
  double drag = 0;          // 1/m, in [0, 1]
};

struct ObjectDesc {
  std::string id;                              // unique among objects AND actors; see docs for the characters allowed
  ShapeDesc shape;
  glm::vec3 position{0.0f};                    // m, centre of the bottom of the bounding box (= ballistic.from when ballistic)
  double yaw = 0;                              // deg, in [-360, 360]
  std::optional<glm::vec3> velocity;           // m/s, constant; moves the object from `position` at time 0
  std::vector<std::string> flags;              // each of "person", "moving", "avoid", "occluding", at most once
  std::map<std::string, double> features;      // name -> value in [0, 1] (3.4.3); "interest" is the 4.4.3 interest value
  std::vector<ObjectKeyDesc> keys;             // keyframed motion; excludes velocity and ballistic
  std::optional<BallisticDesc> ballistic;      // projectile motion; excludes velocity, keys and position
  glm::vec3 colour{0.7f, 0.7f, 0.7f};          // linear RGB, each in [0, 1]; only for display
};

// An attention request given in the scene (4.4.2), sent to the actor's attention manager at `time`.
struct RequestDesc {
  enum Kind { Immediate, Monitor, Purge, Search };
  enum Target { None, Object, Location, Local };
  double time = 0;                        // s, in [0, scene length]
  Kind kind = Immediate;
  Target target = None;                   // None only for search (and for a purge of everything)
  std::string object;                     // id of an object or actor; Target::Object
  glm::vec3 point{0.0f};                  // m, world position (Location) or direction relative to the head (Local)
  int glance = -1;                        // -1 don't care, 0 gaze, 1 glance
  int move_eyes = -1;                     // -1 don't care, 0 no, 1 yes
  std::optional<double> min_distance;     // m, signed along the actor's forward; absent: no minimum
  std::optional<double> interval;         // s, > 0, monitoring only (required for monitor)
  std::optional<double> next_look_time;   // s, first look of a monitor request; absent: at `time`
  std::optional<int> max_looks;           // >= 1, monitoring only; absent: unlimited
  std::string feature;                    // feature name; search only (required for search)
};

// A motion clip played on the actor (issue 4).
struct PlayDesc {
  double time = 0;          // s, start, in [0, scene length]
  std::string motion;       // path to a BVH file (resolveAssetPath)
  bool loop = false;
  std::string rig;          // rig mapping name; empty: detected
};

// One contact argument of a competence invocation (issue 7): an object or actor id, a position,
// or one of the two ways for the actor to find its own target.
struct ContactSearch {
  bool operator==(const ContactSearch&) const = default;
};
struct ContactReact {
  bool operator==(const ContactReact&) const = default;
};
using ContactArgDesc = std::variant<std::string /*object or actor id*/, glm::vec3 /*m, world*/, ContactSearch, ContactReact>;

struct CompetenceInvocationDesc {
  double time = 0;                                  // s, in [0, scene length]
  std::string file;                                 // competence JSON (resolveAssetPath)
  std::map<std::string, ContactArgDesc> contacts;   // contact name -> argument; a contact left out uses its original position
  // The user's values for the competence's secondary-action parameters (5.7's sliders), each kept
  // inside the designer's range when the competence starts; a parameter left out takes the designer's
  // standard (or fixed) value. Names are checked against the competence when the scene is built.
  std::map<std::string, std::map<std::string, double>> params;  // period -> parameter -> value
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> contactParams;  // period -> contact -> parameter -> value
  bool operator==(const CompetenceInvocationDesc&) const = default;
};

// A "walk to" command (the GUI's menu item, or written by hand): at `time` the actor walks to an
// object (where it is at that time) or to a floor point, replacing the rest of its path.
struct WalkToDesc {
  double time = 0;                 // s, in [0, scene length]
  std::string object;              // id of an object or actor; empty: `position`
  glm::vec3 position{0.0f};        // m, world floor point (y ignored); when `object` is empty
  std::optional<double> face_yaw;  // deg, heading to turn to on arrival, in [-360, 360]; absent: as it arrives
  bool operator==(const WalkToDesc&) const = default;
};

struct ActorDesc {
  std::string id;                              // shares the id space with objects
  glm::vec3 position{0.0f};                    // m, the point between the feet on the ground
  double yaw = 0;                              // deg, in [-360, 360]
  std::string walk = "motions/walk.bvh";       // walking clip (resolveAssetPath)
  std::vector<glm::vec3> destinations;         // m, control points of the walking path, in order
  // Parameter blocks: JSON objects of name -> value, each name one of scene_params.h's tables,
  // each value of the right type and inside its range. Names left out take the table's default.
  nlohmann::json attention = nlohmann::json::object();   // 4.4.5
  nlohmann::json walking = nlohmann::json::object();     // chapter 6
  std::map<std::string, double> features;                // the actor's own reaction values (3.4.3), each in [0, 1]
  std::map<std::string, std::map<std::string, double>> substitute_features;  // object id -> feature -> value in [0, 1]
  std::vector<RequestDesc> requests;
  std::vector<PlayDesc> play;
  std::vector<CompetenceInvocationDesc> competences;
  std::vector<WalkToDesc> walks;  // "walk to" commands, in time order or not
};

// A fixed camera. Follow and face cameras are chosen by name at the command line instead.
struct CameraDesc {
  std::string name;            // unique among cameras; same characters as ids
  glm::vec3 position{0.0f, 1.6f, -5.0f};  // m
  glm::vec3 target{0.0f, 1.0f, 0.0f};     // m, the point looked at; differs from position
  double fov_deg = 50;         // deg, vertical field of view, in (0, 170]
};

struct SceneDescription {
  std::string format = "geppetto-scene/1";
  std::string description;     // free text: what the scene shows
  double fps = 25;             // frames per second, in (0, 1000]
  int frames = 500;            // scene length in frames, in [1, SceneLimits::maxFrames]
  uint64_t seed = 1;           // key of every random draw
  std::vector<ObjectDesc> objects;
  std::vector<ActorDesc> actors;
  std::vector<CameraDesc> cameras;
  std::string sourcePath;      // folder relative paths are resolved against (the file's folder); not saved

  double length() const { return frames / fps; }  // s
};

// Limits enforced before anything is allocated for the item concerned; each error names its limit.
struct SceneLimits {
  static constexpr uint64_t maxFileBytes = 256ull << 20;   // 256 MiB
  static constexpr int maxNestingDepth = 32;
  static constexpr size_t maxStringLength = 4096;          // bytes, any string (paths, text)
  static constexpr size_t maxIdLength = 64;                // bytes, ids, names, feature names
  static constexpr int maxFrames = 10'000'000;
  static constexpr size_t maxObjects = 1'000'000;
  static constexpr size_t maxActors = 100'000;
  static constexpr size_t maxCameras = 1'000;
  static constexpr size_t maxKeys = 1'000'000;             // per object
  static constexpr size_t maxItemsPerList = 100'000;       // per actor: destinations, requests, play, competences; features per object
  static constexpr double maxCoordinate = 1e6;             // m, |x|, |y|, |z| of any position
  static constexpr double maxSpeed = 1000;                 // m/s
};

// Reads and validates a scene file. Throws gp::Error("FILE: JSON.PATH: reason"), or for JSON
// syntax "FILE: line L, column C: reason". Sets sourcePath to the file's folder.
SceneDescription loadScene(const std::string& path);

// Validates an already-parsed document; `fileNameForMessages` starts every error message.
// sourcePath is left empty (relative paths then resolve against the current folder, then the
// repository).
SceneDescription parseScene(const nlohmann::json& doc, const std::string& fileNameForMessages);

// Parses JSON text with the same limits and messages as loadScene.
SceneDescription parseSceneText(const std::string& text, const std::string& fileNameForMessages);

// The canonical JSON of a description (every field written, defaults included); parseScene of it
// gives the same description back.
nlohmann::json sceneToJson(const SceneDescription& scene);

// Validates, then writes atomically: a temporary file in the same folder, flushed and fsynced, then
// renamed over `path`. On any failure the previous file is untouched and the error says so.
void saveScene(const SceneDescription& scene, const std::string& path);

// Where an asset path from the scene lives: absolute paths as they are; relative ones against the
// scene's folder if the file exists there, else against the repository (GEPPETTO_SOURCE_DIR) if it
// exists there, else the scene-folder path (so the reader's error names where it looked first).
std::string resolveAssetPath(const SceneDescription& scene, const std::string& path);

// The names a flag may have, in the order of ObjectDesc::flags' comment.
const std::vector<std::string>& objectFlagNames();

}  // namespace gp
