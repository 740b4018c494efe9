#include "world/scene_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "comms/error.h"
#include "world/scene_params.h"

namespace gp {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const char* kFormat = "geppetto-scene/1";

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// What a value is, for messages ("got a string").
std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::string: {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "\"" + s + "\"";
    }
    case json::value_t::array: return "an array of " + std::to_string(j.size());
    case json::value_t::object: return "an object";
    case json::value_t::number_float: return fmt(j.get<double>());
    default: return j.dump();
  }
}

size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// "did you mean 'x'?" for a near miss, otherwise the list of what is allowed.
std::string suggest(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  size_t bestD = SIZE_MAX;
  for (const auto& k : known) {
    const size_t d = levenshtein(word, k);
    if (d < bestD) bestD = d, best = k;
  }
  if (!best.empty() && bestD <= std::max<size_t>(2, best.size() / 3)) return "did you mean '" + best + "'?";
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "'" : ", '") + k + "'";
  return "expected one of " + list;
}

std::string join(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }
std::string at(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }

// Reads one document. Every check throws "FILE: PATH: reason".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw Error(file_ + ": " + (path.empty() ? std::string("(top level)") : path) + ": " + reason);
  }

  void object(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, "expected an object, got " + describe(j));
  }

  void keys(const json& j, const std::string& path, const std::vector<std::string>& known) const {
    object(j, path);
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find(known.begin(), known.end(), it.key()) == known.end())
        fail(join(path, it.key()), "unknown key '" + it.key() + "'; " + suggest(it.key(), known));
  }

  const json& required(const json& j, const std::string& path, const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) fail(join(path, key), "missing (required)");
    return *it;
  }

  double number(const json& j, const std::string& path, double lo, double hi) const {
    if (!j.is_number()) fail(path, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + describe(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "expected a finite number, got " + fmt(v));
    if (v < lo || v > hi) fail(path, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    return v;
  }

  // A number > lo (strictly) and <= hi.
  double positive(const json& j, const std::string& path, double lo, double hi) const {
    const double v = number(j, path, -std::numeric_limits<double>::max(), hi);
    if (!(v > lo)) fail(path, "expected a number greater than " + fmt(lo) + ", got " + fmt(v));
    return v;
  }

  int64_t integer(const json& j, const std::string& path, int64_t lo, int64_t hi) const {
    const std::string want = "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got ";
    if (j.is_number_integer()) {
      if (j.is_number_unsigned() && j.get<uint64_t>() > static_cast<uint64_t>(hi)) fail(path, want + describe(j));
      const int64_t v = j.get<int64_t>();
      if (v < lo || v > hi) fail(path, want + std::to_string(v));
      return v;
    }
    if (j.is_number_float()) {
      const double d = j.get<double>();
      if (std::isfinite(d) && d == std::floor(d) && d >= static_cast<double>(lo) && d <= static_cast<double>(hi))
        return static_cast<int64_t>(d);
    }
    fail(path, want + describe(j));
  }

  bool boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, "expected true or false, got " + describe(j));
    return j.get<bool>();
  }

  std::string string(const json& j, const std::string& path, bool allowEmpty = false) const {
    if (!j.is_string()) fail(path, "expected a string, got " + describe(j));
    const auto& s = j.get_ref<const std::string&>();
    if (s.size() > SceneLimits::maxStringLength)
      fail(path, "string of " + std::to_string(s.size()) + " bytes is longer than the limit max_string_length = " +
                     std::to_string(SceneLimits::maxStringLength));
    if (!allowEmpty && s.empty()) fail(path, "expected a non-empty string");
    return s;
  }

  // Ids, names and feature names: 1-64 of letters, digits, '_' and '-'. No '.', which separates
  // the parts of a --set path, and nothing that needs quoting on a command line.
  std::string name(const json& j, const std::string& path, const char* what = "id") const {
    if (!j.is_string()) fail(path, std::string("expected a string ") + what + ", got " + describe(j));
    return checkName(j.get_ref<const std::string&>(), path, what);
  }

  std::string checkName(const std::string& s, const std::string& path, const char* what) const {
    if (s.empty()) fail(path, std::string("empty ") + what);
    if (s.size() > SceneLimits::maxIdLength)
      fail(path, std::string(what) + " of " + std::to_string(s.size()) + " bytes is longer than the limit max_id_length = " +
                     std::to_string(SceneLimits::maxIdLength));
    for (char c : s) {
      if (c == '.') fail(path, std::string(what) + " '" + s + "' contains '.', which separates the parts of a comm path");
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
        fail(path, std::string(what) + " '" + s + "' may contain only letters, digits, '_' and '-'");
    }
    return s;
  }

  glm::vec3 vec3(const json& j, const std::string& path, double maxAbs = SceneLimits::maxCoordinate) const {
    const std::string want = "expected an array of 3 numbers";
    if (!j.is_array() || j.size() != 3) fail(path, want + ", got " + describe(j));
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
      const json& e = j[i];
      if (!e.is_number()) fail(path, want + "; element " + std::to_string(i) + " is " + describe(e));
      const double d = e.get<double>();
      if (!std::isfinite(d)) fail(path, want + "; element " + std::to_string(i) + " is not finite");
      if (std::fabs(d) > maxAbs)
        fail(path, "element " + std::to_string(i) + " = " + fmt(d) + " is outside [-" + fmt(maxAbs) + ", " + fmt(maxAbs) + "]");
      v[i] = static_cast<float>(d);
    }
    return v;
  }

  void arraySize(const json& j, const std::string& path, size_t limit, const char* limitName) const {
    if (!j.is_array()) fail(path, "expected an array, got " + describe(j));
    if (j.size() > limit)
      fail(path, std::to_string(j.size()) + " entries exceed the limit " + limitName + " = " + std::to_string(limit));
  }

  // A map of feature name -> value in [0, 1].
  std::map<std::string, double> features(const json& j, const std::string& path) const {
    object(j, path);
    if (j.size() > SceneLimits::maxItemsPerList)
      fail(path, std::to_string(j.size()) + " features exceed the limit max_items_per_list = " +
                     std::to_string(SceneLimits::maxItemsPerList));
    std::map<std::string, double> out;
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = join(path, it.key());
      checkName(it.key(), p, "feature name");
      out[it.key()] = number(it.value(), p, 0, 1);
    }
    return out;
  }

  double time(const json& j, const std::string& path) const {
    const double t = number(j, path, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
    if (t < 0) fail(path, "time " + fmt(t) + " s is before the scene's start");
    if (t > length_) fail(path, "time " + fmt(t) + " s is beyond the scene's length of " + fmt(length_) + " s");
    return t;
  }

  double duration(const json& j, const std::string& path) const {
    const double d = number(j, path, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
    if (!(d > 0)) fail(path, "expected a duration greater than 0 s, got " + fmt(d));
    if (d > length_) fail(path, "duration " + fmt(d) + " s is longer than the scene's length of " + fmt(length_) + " s");
    return d;
  }

  double angle(const json& j, const std::string& path) const { return number(j, path, -360, 360); }

  json params(const json& j, const std::string& path, std::span<const ParamSpec> table) const;

  SceneDescription scene(const json& doc);

 private:
  ShapeDesc shape(const json& j, const std::string& path) const;
  ObjectDesc objectDesc(const json& j, const std::string& path) const;
  ActorDesc actor(const json& j, const std::string& path) const;
  RequestDesc request(const json& j, const std::string& path) const;
  PlayDesc play(const json& j, const std::string& path) const;
  WalkToDesc walkTo(const json& j, const std::string& path) const;
  CompetenceInvocationDesc competence(const json& j, const std::string& path) const;
  CameraDesc camera(const json& j, const std::string& path) const;

  std::string file_;
  double length_ = 0;  // s
};

json Reader::params(const json& j, const std::string& path, std::span<const ParamSpec> table) const {
  object(j, path);
  std::vector<std::string> known;
  for (const auto& p : table) known.push_back(p.name);
  json out = json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = join(path, it.key());
    const ParamSpec* spec = findParam(table, it.key());
    if (!spec) fail(p, "unknown parameter '" + it.key() + "'; " + suggest(it.key(), known));
    switch (spec->kind) {
      case ParamKind::Number: out[it.key()] = number(it.value(), p, spec->min, spec->max); break;
      case ParamKind::Integer:
        out[it.key()] = integer(it.value(), p, static_cast<int64_t>(spec->min), static_cast<int64_t>(spec->max));
        break;
      case ParamKind::Flag: out[it.key()] = boolean(it.value(), p); break;
      case ParamKind::Direction: {
        const glm::vec3 v = vec3(it.value(), p, spec->max);
        if (v == glm::vec3(0.0f)) fail(p, "a direction may not be zero");
        out[it.key()] = json::array({static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)});
        break;
      }
    }
  }
  return out;
}

ShapeDesc Reader::shape(const json& j, const std::string& path) const {
  keys(j, path, {"box", "cylinder", "sphere", "mesh"});
  if (j.size() != 1) fail(path, "expected exactly one of 'box', 'cylinder', 'sphere', 'mesh', got " + std::to_string(j.size()));
  ShapeDesc s;
  const std::string key = j.begin().key();
  const json& v = j.begin().value();
  const std::string p = join(path, key);
  const double maxSize = 2 * SceneLimits::maxCoordinate;
  if (key == "box") {
    s.kind = ShapeDesc::Box;
    const std::string want = "expected an array of 3 positive numbers (width, height, depth in m)";
    if (!v.is_array() || v.size() != 3) fail(p, want + ", got " + describe(v));
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number()) fail(p, want + "; element " + std::to_string(i) + " is " + describe(v[i]));
      const double d = v[i].get<double>();
      if (!std::isfinite(d) || !(d > 0) || d > maxSize)
        fail(p, want + "; element " + std::to_string(i) + " is " + fmt(d));
      s.box[i] = static_cast<float>(d);
    }
  } else if (key == "cylinder") {
    s.kind = ShapeDesc::Cylinder;
    keys(v, p, {"radius", "height"});
    s.radius = positive(required(v, p, "radius"), join(p, "radius"), 0, maxSize);
    s.height = positive(required(v, p, "height"), join(p, "height"), 0, maxSize);
  } else if (key == "sphere") {
    s.kind = ShapeDesc::Sphere;
    s.radius = positive(v, p, 0, maxSize);
  } else {
    s.kind = ShapeDesc::Mesh;
    s.mesh = string(v, p);
  }
  return s;
}

ObjectDesc Reader::objectDesc(const json& j, const std::string& path) const {
  keys(j, path, {"id", "shape", "position", "yaw", "velocity", "flags", "features", "keys", "ballistic", "colour"});
  ObjectDesc o;
  o.id = name(required(j, path, "id"), join(path, "id"));
  o.shape = shape(required(j, path, "shape"), join(path, "shape"));
  if (auto it = j.find("position"); it != j.end()) o.position = vec3(*it, join(path, "position"));
  if (auto it = j.find("yaw"); it != j.end()) o.yaw = angle(*it, join(path, "yaw"));
  if (auto it = j.find("velocity"); it != j.end()) o.velocity = vec3(*it, join(path, "velocity"), SceneLimits::maxSpeed);
  if (auto it = j.find("flags"); it != j.end()) {
    const std::string p = join(path, "flags");
    arraySize(*it, p, objectFlagNames().size(), "number_of_flags");
    for (size_t i = 0; i < it->size(); ++i) {
      const std::string f = string((*it)[i], at(p, i));
      if (std::find(objectFlagNames().begin(), objectFlagNames().end(), f) == objectFlagNames().end())
        fail(at(p, i), "unknown flag '" + f + "'; " + suggest(f, objectFlagNames()));
      if (std::find(o.flags.begin(), o.flags.end(), f) != o.flags.end()) fail(at(p, i), "flag '" + f + "' given twice");
      o.flags.push_back(f);
    }
  }
  if (auto it = j.find("features"); it != j.end()) o.features = features(*it, join(path, "features"));
  if (auto it = j.find("keys"); it != j.end()) {
    const std::string p = join(path, "keys");
    arraySize(*it, p, SceneLimits::maxKeys, "max_keys");
    o.keys.reserve(it->size());
    for (size_t i = 0; i < it->size(); ++i) {
      const json& k = (*it)[i];
      const std::string kp = at(p, i);
      keys(k, kp, {"time", "position", "yaw"});
      ObjectKeyDesc key;
      key.time = time(required(k, kp, "time"), join(kp, "time"));
      if (auto pi = k.find("position"); pi != k.end()) key.position = vec3(*pi, join(kp, "position"));
      if (auto yi = k.find("yaw"); yi != k.end()) key.yaw = angle(*yi, join(kp, "yaw"));
      if (!key.position && !key.yaw) fail(kp, "a key needs a 'position' or a 'yaw' (or both)");
      if (!o.keys.empty() && !(key.time > o.keys.back().time))
        fail(join(kp, "time"), "key times must increase: " + fmt(key.time) + " s follows " + fmt(o.keys.back().time) + " s");
      o.keys.push_back(key);
    }
  }
  if (auto it = j.find("ballistic"); it != j.end()) {
    const std::string p = join(path, "ballistic");
    keys(*it, p, {"launch_time", "from", "speed", "elevation", "azimuth", "drag"});
    BallisticDesc b;
    b.launch_time = time(required(*it, p, "launch_time"), join(p, "launch_time"));
    b.from = vec3(required(*it, p, "from"), join(p, "from"));
    b.speed = number(required(*it, p, "speed"), join(p, "speed"), 0, SceneLimits::maxSpeed);
    b.elevation = number(required(*it, p, "elevation"), join(p, "elevation"), -90, 90);
    if (auto a = it->find("azimuth"); a != it->end()) b.azimuth = angle(*a, join(p, "azimuth"));
    if (auto d = it->find("drag"); d != it->end()) b.drag = number(*d, join(p, "drag"), 0, 1);
    o.ballistic = b;
    // One way of moving at a time, so the World never has to guess which wins.
    if (j.contains("position")) fail(join(path, "position"), "a ballistic object starts at ballistic.from; give no 'position'");
    o.position = b.from;
  }
  const int movers = (o.velocity ? 1 : 0) + (o.keys.empty() ? 0 : 1) + (o.ballistic ? 1 : 0);
  if (movers > 1) fail(path, "'velocity', 'keys' and 'ballistic' exclude each other: give at most one");
  if (auto it = j.find("colour"); it != j.end()) {
    o.colour = vec3(*it, join(path, "colour"), 1);
    for (int i = 0; i < 3; ++i)
      if (o.colour[i] < 0) fail(join(path, "colour"), "colour components must be in [0, 1]");
  }
  return o;
}

RequestDesc Reader::request(const json& j, const std::string& path) const {
  keys(j, path, {"time", "kind", "object", "location", "local", "glance", "move_eyes", "min_distance", "interval",
                 "next_look_time", "max_looks", "feature"});
  RequestDesc r;
  if (auto it = j.find("time"); it != j.end()) r.time = time(*it, join(path, "time"));
  const std::string kp = join(path, "kind");
  const std::string kind = string(required(j, path, "kind"), kp);
  static const std::vector<std::string> kinds{"immediate", "monitor", "purge", "search"};
  const auto ki = std::find(kinds.begin(), kinds.end(), kind);
  if (ki == kinds.end()) fail(kp, "unknown request kind '" + kind + "'; " + suggest(kind, kinds));
  r.kind = static_cast<RequestDesc::Kind>(ki - kinds.begin());

  int targets = 0;
  if (auto it = j.find("object"); it != j.end()) r.target = RequestDesc::Object, r.object = name(*it, join(path, "object")), ++targets;
  if (auto it = j.find("location"); it != j.end()) r.target = RequestDesc::Location, r.point = vec3(*it, join(path, "location")), ++targets;
  if (auto it = j.find("local"); it != j.end()) {
    r.target = RequestDesc::Local, r.point = vec3(*it, join(path, "local")), ++targets;
    if (r.point == glm::vec3(0.0f)) fail(join(path, "local"), "a direction may not be zero");
  }
  if (targets > 1) fail(path, "'object', 'location' and 'local' exclude each other: give one target");
  const bool search = r.kind == RequestDesc::Search;
  const bool monitor = r.kind == RequestDesc::Monitor;
  if (search && targets) fail(path, "a search request names a 'feature', not a target");
  if (!search && r.kind != RequestDesc::Purge && !targets) fail(path, "an " + kind + " request needs a target: 'object', 'location' or 'local'");
  if (auto it = j.find("feature"); it != j.end()) {
    if (!search) fail(join(path, "feature"), "only a search request takes a 'feature'");
    r.feature = name(*it, join(path, "feature"), "feature name");
  } else if (search) {
    fail(join(path, "feature"), "missing: a search request needs the 'feature' it looks for");
  }
  auto tri = [&](const char* key, int& out) {
    if (auto it = j.find(key); it != j.end()) out = static_cast<int>(integer(*it, join(path, key), -1, 1));
  };
  tri("glance", r.glance);
  tri("move_eyes", r.move_eyes);
  if (auto it = j.find("min_distance"); it != j.end())
    r.min_distance = number(*it, join(path, "min_distance"), -SceneLimits::maxCoordinate, SceneLimits::maxCoordinate);
  auto monitorOnly = [&](const char* key) {
    if (!monitor && j.contains(key)) fail(join(path, key), std::string("only a monitor request takes '") + key + "'");
  };
  monitorOnly("interval");
  monitorOnly("next_look_time");
  monitorOnly("max_looks");
  if (monitor) {
    r.interval = duration(required(j, path, "interval"), join(path, "interval"));
    if (auto it = j.find("next_look_time"); it != j.end()) r.next_look_time = time(*it, join(path, "next_look_time"));
    if (auto it = j.find("max_looks"); it != j.end()) r.max_looks = static_cast<int>(integer(*it, join(path, "max_looks"), 1, 1'000'000));
  }
  return r;
}

PlayDesc Reader::play(const json& j, const std::string& path) const {
  keys(j, path, {"time", "motion", "loop", "rig"});
  PlayDesc p;
  if (auto it = j.find("time"); it != j.end()) p.time = time(*it, join(path, "time"));
  p.motion = string(required(j, path, "motion"), join(path, "motion"));
  if (auto it = j.find("loop"); it != j.end()) p.loop = boolean(*it, join(path, "loop"));
  if (auto it = j.find("rig"); it != j.end()) p.rig = name(*it, join(path, "rig"), "rig name");
  return p;
}

WalkToDesc Reader::walkTo(const json& j, const std::string& path) const {
  keys(j, path, {"time", "object", "position", "face_yaw"});
  WalkToDesc w;
  if (auto it = j.find("time"); it != j.end()) w.time = time(*it, join(path, "time"));
  const auto o = j.find("object"), p = j.find("position");
  if ((o == j.end()) == (p == j.end())) fail(path, "give exactly one of \"object\" (an id) and \"position\" ([x, y, z])");
  if (o != j.end()) w.object = name(*o, join(path, "object"));
  else w.position = vec3(*p, join(path, "position"));
  if (auto it = j.find("face_yaw"); it != j.end()) w.face_yaw = angle(*it, join(path, "face_yaw"));
  return w;
}

CompetenceInvocationDesc Reader::competence(const json& j, const std::string& path) const {
  keys(j, path, {"time", "file", "contacts", "params", "contact_params"});
  CompetenceInvocationDesc c;
  if (auto it = j.find("time"); it != j.end()) c.time = time(*it, join(path, "time"));
  c.file = string(required(j, path, "file"), join(path, "file"));
  if (auto it = j.find("contacts"); it != j.end()) {
    const std::string p = join(path, "contacts");
    object(*it, p);
    if (it->size() > SceneLimits::maxItemsPerList) fail(p, "too many contacts (limit max_items_per_list)");
    for (auto ci = it->begin(); ci != it->end(); ++ci) {
      const std::string cp = join(p, ci.key());
      checkName(ci.key(), cp, "contact name");
      const json& v = ci.value();
      if (v.is_array()) {
        c.contacts[ci.key()] = vec3(v, cp);
      } else if (v.is_string()) {
        const std::string s = v.get<std::string>();
        if (s == "search") c.contacts[ci.key()] = ContactSearch{};
        else if (s == "react") c.contacts[ci.key()] = ContactReact{};
        else c.contacts[ci.key()] = name(v, cp);
      } else {
        fail(cp, "expected an object or actor id, a position [x, y, z], \"search\" or \"react\", got " + describe(v));
      }
    }
  }
  // period -> parameter -> number; the competence's own ranges are checked when it is loaded.
  auto values = [&](const json& m, const std::string& p) {
    object(m, p);
    if (m.size() > SceneLimits::maxItemsPerList) fail(p, "too many parameters (limit max_items_per_list)");
    std::map<std::string, double> out;
    for (auto it = m.begin(); it != m.end(); ++it) {
      checkName(it.key(), join(p, it.key()), "parameter name");
      out[it.key()] = number(it.value(), join(p, it.key()), -1e6, 1e6);
    }
    return out;
  };
  if (auto it = j.find("params"); it != j.end()) {
    const std::string p = join(path, "params");
    object(*it, p);
    if (it->size() > SceneLimits::maxItemsPerList) fail(p, "too many periods (limit max_items_per_list)");
    for (auto pi = it->begin(); pi != it->end(); ++pi) {
      checkName(pi.key(), join(p, pi.key()), "period name");
      c.params[pi.key()] = values(pi.value(), join(p, pi.key()));
    }
  }
  if (auto it = j.find("contact_params"); it != j.end()) {
    const std::string p = join(path, "contact_params");
    object(*it, p);
    if (it->size() > SceneLimits::maxItemsPerList) fail(p, "too many periods (limit max_items_per_list)");
    for (auto pi = it->begin(); pi != it->end(); ++pi) {
      const std::string pp = join(p, pi.key());
      checkName(pi.key(), pp, "period name");
      object(pi.value(), pp);
      if (pi.value().size() > SceneLimits::maxItemsPerList) fail(pp, "too many contacts (limit max_items_per_list)");
      for (auto ci = pi.value().begin(); ci != pi.value().end(); ++ci) {
        checkName(ci.key(), join(pp, ci.key()), "contact name");
        c.contactParams[pi.key()][ci.key()] = values(ci.value(), join(pp, ci.key()));
      }
    }
  }
  return c;
}

ActorDesc Reader::actor(const json& j, const std::string& path) const {
  keys(j, path, {"id", "position", "yaw", "walk", "destinations", "attention", "walking", "features",
                 "substitute_features", "requests", "play", "competences", "walks"});
  ActorDesc a;
  a.id = name(required(j, path, "id"), join(path, "id"));
  if (auto it = j.find("position"); it != j.end()) a.position = vec3(*it, join(path, "position"));
  if (auto it = j.find("yaw"); it != j.end()) a.yaw = angle(*it, join(path, "yaw"));
  if (auto it = j.find("walk"); it != j.end()) a.walk = string(*it, join(path, "walk"));
  if (auto it = j.find("destinations"); it != j.end()) {
    const std::string p = join(path, "destinations");
    arraySize(*it, p, SceneLimits::maxItemsPerList, "max_items_per_list");
    a.destinations.reserve(it->size());
    for (size_t i = 0; i < it->size(); ++i) a.destinations.push_back(vec3((*it)[i], at(p, i)));
  }
  if (auto it = j.find("attention"); it != j.end()) a.attention = params(*it, join(path, "attention"), attentionParams());
  if (auto it = j.find("walking"); it != j.end()) {
    a.walking = params(*it, join(path, "walking"), walkingParams());
    auto value = [&](const char* n) {
      return a.walking.contains(n) ? a.walking[n].get<double>() : findParam(walkingParams(), n)->def;
    };
    if (value("stop_ttc") > value("safe_ttc"))
      fail(join(path, "walking.stop_ttc"), "stop_ttc (" + fmt(value("stop_ttc")) + " s) may not exceed safe_ttc (" +
                                                fmt(value("safe_ttc")) + " s)");
  }
  if (auto it = j.find("features"); it != j.end()) a.features = features(*it, join(path, "features"));
  if (auto it = j.find("substitute_features"); it != j.end()) {
    const std::string p = join(path, "substitute_features");
    object(*it, p);
    if (it->size() > SceneLimits::maxItemsPerList) fail(p, "too many entries (limit max_items_per_list)");
    for (auto si = it->begin(); si != it->end(); ++si) {
      checkName(si.key(), join(p, si.key()), "id");
      a.substitute_features[si.key()] = features(si.value(), join(p, si.key()));
    }
  }
  auto list = [&](const char* key, auto& out, auto read) {
    if (auto it = j.find(key); it != j.end()) {
      const std::string p = join(path, key);
      arraySize(*it, p, SceneLimits::maxItemsPerList, "max_items_per_list");
      out.reserve(it->size());
      for (size_t i = 0; i < it->size(); ++i) out.push_back((this->*read)((*it)[i], at(p, i)));
    }
  };
  list("requests", a.requests, &Reader::request);
  list("play", a.play, &Reader::play);
  list("competences", a.competences, &Reader::competence);
  list("walks", a.walks, &Reader::walkTo);
  return a;
}

CameraDesc Reader::camera(const json& j, const std::string& path) const {
  keys(j, path, {"name", "position", "target", "fov_deg"});
  CameraDesc c;
  c.name = name(required(j, path, "name"), join(path, "name"), "camera name");
  c.position = vec3(required(j, path, "position"), join(path, "position"));
  c.target = vec3(required(j, path, "target"), join(path, "target"));
  if (c.position == c.target) fail(join(path, "target"), "the target is at the camera's position");
  if (auto it = j.find("fov_deg"); it != j.end()) {
    c.fov_deg = number(*it, join(path, "fov_deg"), 0, 170);
    if (!(c.fov_deg > 0)) fail(join(path, "fov_deg"), "expected a field of view greater than 0 degrees");
  }
  return c;
}

SceneDescription Reader::scene(const json& doc) {
  keys(doc, "", {"format", "description", "fps", "frames", "seed", "objects", "actors", "cameras"});
  SceneDescription s;
  const std::string format = string(required(doc, "", "format"), "format");
  if (format != kFormat) fail("format", "unknown format '" + format + "'; expected '" + kFormat + "'");
  if (auto it = doc.find("description"); it != doc.end()) s.description = string(*it, "description", true);
  if (auto it = doc.find("fps"); it != doc.end()) s.fps = positive(*it, "fps", 0, 1000);
  if (auto it = doc.find("frames"); it != doc.end()) s.frames = static_cast<int>(integer(*it, "frames", 1, SceneLimits::maxFrames));
  if (auto it = doc.find("seed"); it != doc.end()) {
    if (it->is_number_unsigned()) s.seed = it->get<uint64_t>();
    else s.seed = static_cast<uint64_t>(integer(*it, "seed", 0, std::numeric_limits<int64_t>::max()));
  }
  length_ = s.length();

  // Every id and where it was first given: objects and actors share one space, since requests
  // and competences may name either.
  std::map<std::string, std::string> ids;
  auto claim = [&](const std::string& id, const std::string& p) {
    if (id == "search" || id == "react") fail(p, "'" + id + "' is reserved (a competence contact's value)");
    auto [it, fresh] = ids.emplace(id, p);
    if (!fresh) fail(p, "duplicate id '" + id + "' (first given at " + it->second + ")");
  };
  if (auto it = doc.find("objects"); it != doc.end()) {
    arraySize(*it, "objects", SceneLimits::maxObjects, "max_objects");
    s.objects.reserve(it->size());
    for (size_t i = 0; i < it->size(); ++i) {
      s.objects.push_back(objectDesc((*it)[i], at("objects", i)));
      claim(s.objects.back().id, at("objects", i) + ".id");
    }
  }
  if (auto it = doc.find("actors"); it != doc.end()) {
    arraySize(*it, "actors", SceneLimits::maxActors, "max_actors");
    s.actors.reserve(it->size());
    for (size_t i = 0; i < it->size(); ++i) {
      s.actors.push_back(actor((*it)[i], at("actors", i)));
      claim(s.actors.back().id, at("actors", i) + ".id");
    }
  }
  if (auto it = doc.find("cameras"); it != doc.end()) {
    arraySize(*it, "cameras", SceneLimits::maxCameras, "max_cameras");
    std::set<std::string> names;
    for (size_t i = 0; i < it->size(); ++i) {
      s.cameras.push_back(camera((*it)[i], at("cameras", i)));
      if (!names.insert(s.cameras.back().name).second)
        fail(at("cameras", i) + ".name", "duplicate camera name '" + s.cameras.back().name + "'");
    }
  }

  // References, now that every id is known.
  for (size_t ai = 0; ai < s.actors.size(); ++ai) {
    const ActorDesc& a = s.actors[ai];
    const std::string ap = at("actors", ai);
    auto ref = [&](const std::string& id, const std::string& p) {
      if (!ids.count(id)) {
        std::vector<std::string> known;
        for (const auto& [k, v] : ids) known.push_back(k);
        fail(p, "no object or actor has the id '" + id + "'" + (known.empty() ? "" : "; " + suggest(id, known)));
      }
      if (id == a.id) fail(p, "actor '" + a.id + "' refers to itself");
    };
    for (const auto& [id, f] : a.substitute_features) ref(id, ap + ".substitute_features." + id);
    for (size_t i = 0; i < a.requests.size(); ++i)
      if (a.requests[i].target == RequestDesc::Object) ref(a.requests[i].object, at(ap + ".requests", i) + ".object");
    for (size_t i = 0; i < a.competences.size(); ++i)
      for (const auto& [contact, arg] : a.competences[i].contacts)
        if (auto* id = std::get_if<std::string>(&arg)) ref(*id, at(ap + ".competences", i) + ".contacts." + contact);
    for (size_t i = 0; i < a.walks.size(); ++i)
      if (!a.walks[i].object.empty()) ref(a.walks[i].object, at(ap + ".walks", i) + ".object");
  }
  return s;
}

// Before the DOM exists: nesting depth and string lengths bound what parsing allocates, and a
// repeated key (which the JSON library would silently overwrite) is reported with its line.
void prescan(const std::string& text, const std::string& file) {
  struct Frame {
    bool isObject;
    bool expectKey;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  int line = 1, col = 0;
  auto where = [&](int l, int c) { return file + ": line " + std::to_string(l) + ", column " + std::to_string(c) + ": "; };
  for (size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    ++col;
    if (ch == '\n') {
      ++line, col = 0;
      continue;
    }
    if (ch == '{' || ch == '[') {
      if (static_cast<int>(stack.size()) >= SceneLimits::maxNestingDepth)
        throw Error(where(line, col) + "nesting deeper than the limit max_nesting_depth = " +
                    std::to_string(SceneLimits::maxNestingDepth));
      stack.push_back({ch == '{', ch == '{', {}});
    } else if (ch == '}' || ch == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (ch == ',') {
      if (!stack.empty() && stack.back().isObject) stack.back().expectKey = true;
    } else if (ch == '"') {
      const int l0 = line, c0 = col;
      const size_t start = i + 1;
      size_t j = start;
      while (j < text.size() && text[j] != '"' && text[j] != '\n') j += (text[j] == '\\') ? 2 : 1;
      const size_t end = std::min(j, text.size());
      if (end - start > SceneLimits::maxStringLength)
        throw Error(where(l0, c0) + "string of " + std::to_string(end - start) +
                    " bytes is longer than the limit max_string_length = " + std::to_string(SceneLimits::maxStringLength));
      if (!stack.empty() && stack.back().isObject && stack.back().expectKey) {
        std::string key = text.substr(start, end - start);
        if (!stack.back().keys.insert(key).second) throw Error(where(l0, c0) + "key '" + key + "' given twice in one object");
        stack.back().expectKey = false;
      }
      col += static_cast<int>(end - i);
      i = end;  // at the closing quote (or where the string broke off: the parser reports that)
    }
  }
}

void depthCheck(const json& doc, const std::string& file) {
  std::vector<std::pair<const json*, int>> todo{{&doc, 1}};
  while (!todo.empty()) {
    auto [j, d] = todo.back();
    todo.pop_back();
    if (!j->is_structured()) continue;
    if (d > SceneLimits::maxNestingDepth)
      throw Error(file + ": nesting deeper than the limit max_nesting_depth = " + std::to_string(SceneLimits::maxNestingDepth));
    for (const auto& e : *j) todo.push_back({&e, d + 1});
  }
}

json vecJson(const glm::vec3& v) {
  return json::array({static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)});
}

}  // namespace

const std::vector<std::string>& objectFlagNames() {
  static const std::vector<std::string> names{"person", "moving", "avoid", "occluding"};
  return names;
}

SceneDescription parseScene(const json& doc, const std::string& fileNameForMessages) {
  depthCheck(doc, fileNameForMessages);
  Reader r(fileNameForMessages);
  try {
    return r.scene(doc);
  } catch (const json::exception& e) {
    // Every value is type-checked before it is read, so this is a bug here; still a clean error.
    throw Error(fileNameForMessages + ": unexpected JSON value (" + e.what() + ")");
  }
}

SceneDescription parseSceneText(const std::string& text, const std::string& file) {
  if (text.size() > SceneLimits::maxFileBytes)
    throw Error(file + ": " + std::to_string(text.size()) + " bytes exceed the limit max_file_bytes = " +
                std::to_string(SceneLimits::maxFileBytes));
  prescan(text, file);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // The library's message carries its own position; give ours in the usual form.
    size_t line = 1, col = 0;
    const size_t upto = std::min<size_t>(e.byte, text.size());
    for (size_t i = 0; i + 1 < upto; ++i) {
      if (text[i] == '\n') ++line, col = 0;
      else ++col;
    }
    std::string reason = e.what();
    if (auto p = reason.find("syntax error"); p != std::string::npos) reason = reason.substr(p);
    else if (auto q = reason.find(": "); q != std::string::npos) reason = reason.substr(q + 2);
    throw Error(file + ": line " + std::to_string(line) + ", column " + std::to_string(col + 1) + ": " + reason);
  } catch (const json::exception& e) {
    // A number literal too large for any number type: the library names the literal but not
    // where it is, so find its first occurrence for the line and column.
    std::string what = e.what();
    std::string literal;
    if (auto a = what.find("parsing '"); a != std::string::npos)
      if (auto b = what.find('\'', a + 9); b != std::string::npos) literal = what.substr(a + 9, b - a - 9);
    const size_t pos = literal.empty() ? std::string::npos : text.find(literal);
    if (pos == std::string::npos) throw Error(file + ": " + what);
    size_t line = 1, col = 1;
    for (size_t i = 0; i < pos; ++i) {
      if (text[i] == '\n') ++line, col = 1;
      else ++col;
    }
    throw Error(file + ": line " + std::to_string(line) + ", column " + std::to_string(col) + ": number " + literal +
                " is out of range");
  }
  return parseScene(doc, file);
}

SceneDescription loadScene(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read the scene file (" + ec.message() + ")");
  if (size > SceneLimits::maxFileBytes)
    throw Error(path + ": " + std::to_string(size) + " bytes exceed the limit max_file_bytes = " +
                std::to_string(SceneLimits::maxFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the scene file (" + std::strerror(errno) + ")");
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) throw Error(path + ": could not read the whole file");
  SceneDescription s = parseSceneText(text, path);
  s.sourcePath = fs::absolute(path).parent_path().string();
  return s;
}

json sceneToJson(const SceneDescription& s) {
  json doc = json::object();
  doc["format"] = s.format;
  doc["description"] = s.description;
  doc["fps"] = s.fps;
  doc["frames"] = s.frames;
  doc["seed"] = s.seed;
  json objects = json::array();
  for (const auto& o : s.objects) {
    json j = json::object();
    j["id"] = o.id;
    switch (o.shape.kind) {
      case ShapeDesc::Box: j["shape"] = {{"box", vecJson(o.shape.box)}}; break;
      case ShapeDesc::Cylinder: j["shape"] = {{"cylinder", {{"radius", o.shape.radius}, {"height", o.shape.height}}}}; break;
      case ShapeDesc::Sphere: j["shape"] = {{"sphere", o.shape.radius}}; break;
      case ShapeDesc::Mesh: j["shape"] = {{"mesh", o.shape.mesh}}; break;
    }
    if (!o.ballistic) j["position"] = vecJson(o.position);
    j["yaw"] = o.yaw;
    if (o.velocity) j["velocity"] = vecJson(*o.velocity);
    j["flags"] = o.flags;
    j["features"] = o.features;
    if (!o.keys.empty()) {
      json keys = json::array();
      for (const auto& k : o.keys) {
        json kj = {{"time", k.time}};
        if (k.position) kj["position"] = vecJson(*k.position);
        if (k.yaw) kj["yaw"] = *k.yaw;
        keys.push_back(kj);
      }
      j["keys"] = keys;
    }
    if (o.ballistic) {
      const auto& b = *o.ballistic;
      j["ballistic"] = {{"launch_time", b.launch_time}, {"from", vecJson(b.from)}, {"speed", b.speed},
                        {"elevation", b.elevation},     {"azimuth", b.azimuth},     {"drag", b.drag}};
    }
    j["colour"] = vecJson(o.colour);
    objects.push_back(j);
  }
  doc["objects"] = objects;
  json actors = json::array();
  static const char* kinds[] = {"immediate", "monitor", "purge", "search"};
  for (const auto& a : s.actors) {
    json j = json::object();
    j["id"] = a.id;
    j["position"] = vecJson(a.position);
    j["yaw"] = a.yaw;
    j["walk"] = a.walk;
    json dests = json::array();
    for (const auto& d : a.destinations) dests.push_back(vecJson(d));
    j["destinations"] = dests;
    j["attention"] = a.attention.is_null() ? json::object() : a.attention;
    j["walking"] = a.walking.is_null() ? json::object() : a.walking;
    j["features"] = a.features;
    j["substitute_features"] = a.substitute_features;
    json requests = json::array();
    for (const auto& r : a.requests) {
      json rj = {{"time", r.time}, {"kind", kinds[r.kind]}};
      if (r.target == RequestDesc::Object) rj["object"] = r.object;
      if (r.target == RequestDesc::Location) rj["location"] = vecJson(r.point);
      if (r.target == RequestDesc::Local) rj["local"] = vecJson(r.point);
      rj["glance"] = r.glance;
      rj["move_eyes"] = r.move_eyes;
      if (r.min_distance) rj["min_distance"] = *r.min_distance;
      if (r.interval) rj["interval"] = *r.interval;
      if (r.next_look_time) rj["next_look_time"] = *r.next_look_time;
      if (r.max_looks) rj["max_looks"] = *r.max_looks;
      if (!r.feature.empty()) rj["feature"] = r.feature;
      requests.push_back(rj);
    }
    j["requests"] = requests;
    json play = json::array();
    for (const auto& p : a.play) {
      json pj = {{"time", p.time}, {"motion", p.motion}, {"loop", p.loop}};
      if (!p.rig.empty()) pj["rig"] = p.rig;
      play.push_back(pj);
    }
    j["play"] = play;
    if (!a.walks.empty()) {
      json walks = json::array();
      for (const auto& w : a.walks) {
        json wj = {{"time", w.time}};
        if (!w.object.empty()) wj["object"] = w.object;
        else wj["position"] = vecJson(w.position);
        if (w.face_yaw) wj["face_yaw"] = *w.face_yaw;
        walks.push_back(wj);
      }
      j["walks"] = walks;
    }
    json comps = json::array();
    for (const auto& c : a.competences) {
      json contacts = json::object();
      for (const auto& [name, arg] : c.contacts) {
        if (auto* id = std::get_if<std::string>(&arg)) contacts[name] = *id;
        else if (auto* p = std::get_if<glm::vec3>(&arg)) contacts[name] = vecJson(*p);
        else if (std::holds_alternative<ContactSearch>(arg)) contacts[name] = "search";
        else contacts[name] = "react";
      }
      json cj = {{"time", c.time}, {"file", c.file}, {"contacts", contacts}};
      if (!c.params.empty()) cj["params"] = c.params;
      if (!c.contactParams.empty()) cj["contact_params"] = c.contactParams;
      comps.push_back(cj);
    }
    j["competences"] = comps;
    actors.push_back(j);
  }
  doc["actors"] = actors;
  json cameras = json::array();
  for (const auto& c : s.cameras)
    cameras.push_back({{"name", c.name}, {"position", vecJson(c.position)}, {"target", vecJson(c.target)}, {"fov_deg", c.fov_deg}});
  doc["cameras"] = cameras;
  return doc;
}

void saveScene(const SceneDescription& scene, const std::string& path) {
  const json doc = sceneToJson(scene);
  // Never write a file that would not load back.
  parseScene(doc, path + " (not saved)");
  const std::string text = doc.dump(2) + "\n";

  auto failed = [&](const std::string& what, int err) {
    throw Error(path + ": could not save (" + what + ": " + std::strerror(err) + "); the previous file is unchanged");
  };
  fs::path target(path);
  fs::path folder = target.parent_path();
  if (folder.empty()) folder = ".";
  std::string tmp = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  int fd = ::mkstemp(tmp.data());
  if (fd < 0) failed("cannot create a temporary file in " + folder.string(), errno);
  auto abandon = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    failed(what, err);
  };
  // Keep the permissions of the file being replaced (mkstemp makes 0600); a new file gets 0644.
  struct stat st {};
  const mode_t mode = (::stat(path.c_str(), &st) == 0) ? (st.st_mode & 07777) : 0644;
  if (::fchmod(fd, mode) != 0) abandon("cannot set the temporary file's permissions");
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("writing the temporary file failed");
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("flushing the temporary file failed");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    failed("closing the temporary file failed", err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    failed("replacing the file failed", err);
  }
  // Make the rename itself durable.
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string resolveAssetPath(const SceneDescription& scene, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  const fs::path local = scene.sourcePath.empty() ? p : fs::path(scene.sourcePath) / p;
  std::error_code ec;
  if (fs::exists(local, ec)) return local.string();
#ifdef GEPPETTO_SOURCE_DIR
  const fs::path repo = fs::path(GEPPETTO_SOURCE_DIR) / p;
  if (fs::exists(repo, ec)) return repo.string();
#endif
  return local.string();
}

}  // namespace gp
