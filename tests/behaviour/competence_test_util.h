#pragma once
// Shared by the competence tests: the shipped competences built through the designer's API (the
// files in motions/competences/ are what these functions save), and a small scene runner.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agents/competence/competence_designer.h"
#include "agents/scene/simulation.h"
#include "world/scene_file.h"

namespace gp::test {

inline std::string repoPath(const std::string& rel) { return std::string(GEPPETTO_SOURCE_DIR) + "/" + rel; }
// A scene shipped in assets/scenes/, by file name.
inline SceneDescription shippedScene(const char* name) { return loadScene(repoPath(std::string("assets/scenes/") + name)); }

inline ParamConstraint fixedAt(double v) {
  ParamConstraint c;
  c.fixed = v;
  return c;
}
inline ParamConstraint ranged(double lo, double standard, double hi) {
  ParamConstraint c;
  c.min = lo;
  c.standard = standard;
  c.max = hi;
  return c;
}

// The drinking motion's periods (motions/drink.json: grasp 1.3 s, at the mouth 2.3 s, drinking
// until 3.3 s, put down at 4.2 s).
inline CompetenceDesigner drinkBase() {
  CompetenceDesigner d;
  d.loadMotion("../drink.bvh", "", repoPath("motions/drink.bvh"));
  d.setName("drink a can with a friend");
  d.addPeriod("reach", 0.0);
  d.addPeriod("lift", 1.3);
  d.addPeriod("drink", 2.3);
  d.addPeriod("put_down", 3.3);
  d.addPeriod("rest", 4.2);
  // The can stood on the counter with its bottom at 0.89 m (its centre at the palm at 0.95 m).
  d.addContact("can", glm::vec3(0.25f, 0.89f, 0.36f));
  d.addContactPoint("can", EndEffector::LeftHand, 1.3, 0.3, Falloff::Linear, false);
  d.addContactPoint("can", EndEffector::LeftHand, 4.2, 0.3, Falloff::Linear, false);
  d.setHoldEffector("can", EndEffector::LeftHand);
  // The friend: a secondary contact, standing 1.5 m ahead and 0.6 m to the right.
  d.addContact("friend", glm::vec3(-0.6f, 0.0f, 1.5f));
  for (const char* p : {"lift", "drink", "put_down"}) d.setParam(p, "hold", fixedAt(1), "can");
  for (const char* p : {"reach", "rest"}) d.setParam(p, "hold", fixedAt(0), "can");
  return d;
}

// Figure 5.15: monitors both, glances at the can and gazes at the friend, head still while
// drinking; immediate looks with per-period probabilities (the look-rate statistic uses them).
inline CompetenceDesigner drinkFriend() {
  CompetenceDesigner d = drinkBase();
  const struct { const char* period; double can, friendLook; } looks[] = {
      {"reach", 0.7, 0.5}, {"lift", 0.3, 0.4}, {"drink", 0.0, 0.0}, {"put_down", 0.5, 0.3}, {"rest", 0.2, 0.6}};
  for (const auto& l : looks) {
    d.setParam(l.period, "look", ranged(0, l.can, 1), "can");
    d.setParam(l.period, "look", ranged(0, l.friendLook, 1), "friend");
  }
  d.setParam("reach", "monitor_start", ranged(0, 1, 1), "can");
  d.setParam("reach", "monitor_start", ranged(0, 1, 1), "friend");
  d.setParamAll("glance", fixedAt(1), "can");
  d.setParamAll("glance", fixedAt(0), "friend");
  d.setParamAll("monitor_interval", ranged(0.5, 1.5, 10), "can");
  d.setParamAll("monitor_interval", ranged(0.5, 2.5, 10), "friend");
  d.setParam("drink", "head_still", fixedAt(1));
  return d;
}

// Figure 5.16: an immediate look at the can as it is picked up, the friend monitored with glances,
// facing forward (and the head still) while drinking.
inline CompetenceDesigner drinkLookForward() {
  CompetenceDesigner d = drinkBase();
  d.setParam("reach", "look", fixedAt(1), "can");
  d.setParam("reach", "monitor_start", fixedAt(1), "friend");
  d.setParamAll("glance", fixedAt(1), "friend");
  d.setParam("drink", "face_forward", fixedAt(1));
  return d;
}

// Figures 5.17 (no requests; the scene turns the default direction towards the friend, the head
// is not kept still) and 5.18 (no secondary actions at all: the can is not held either).
inline CompetenceDesigner drinkUndirected() { return drinkBase(); }
inline CompetenceDesigner drinkBare() {
  CompetenceDesigner d = drinkBase();
  d.setParamAll("hold", fixedAt(0), "can");
  return d;
}

// Catching (Figures 5.11-5.13): both palms on a 0.12 m ball at 1.2 s, held in the left hand after.
inline CompetenceDesigner catchBall() {
  CompetenceDesigner d;
  d.loadMotion("../catch.bvh", "", repoPath("motions/catch.bvh"));
  d.setName("catch a large ball");
  d.addPeriod("ready", 0.0);
  d.addPeriod("catch", 1.2);
  d.addContact("ball", glm::vec3(0.0f, 1.15f, 0.45f));  // the ball's bottom when caught (centre 1.27 m)
  d.addContactPoint("ball", EndEffector::LeftHand, 1.2, 0.5, Falloff::Smoothstep, false);
  d.addContactPoint("ball", EndEffector::RightHand, 1.2, 0.5, Falloff::Smoothstep, false);
  d.setHoldEffector("ball", EndEffector::LeftHand);
  d.setParam("ready", "look", fixedAt(1), "ball");
  d.setParam("catch", "hold", fixedAt(1), "ball");
  return d;
}

// Putting a ball on a shelf (Figures 5.19-5.20): picked from a table on the right, put on a shelf
// on the left; looks at the ball when picking it up and at the shelf when putting it down.
inline CompetenceDesigner shelfBall() {
  CompetenceDesigner d;
  d.loadMotion("../place.bvh", "", repoPath("motions/place.bvh"));
  d.setName("put a ball on a shelf");
  d.addPeriod("reach", 0.0);
  d.addPeriod("lift", 1.4);
  d.addPeriod("place", 2.4);
  d.addPeriod("release", 3.2);
  d.addContact("ball", glm::vec3(-0.4f, 0.85f, 0.3f));   // bottom of a 0.1 m ball on the table
  d.addContactPoint("ball", EndEffector::RightHand, 1.4, 0.3, Falloff::Linear, true);
  // The shelf is an object argument: its position is its floor point; the ball went on its top.
  d.addContact("shelf", glm::vec3(0.36f, 0.0f, 0.33f));
  d.addContactPoint("shelf", EndEffector::RightHand, 3.2, 0.3, Falloff::Linear, true);
  d.setHoldEffector("ball", EndEffector::RightHand);
  d.setParam("reach", "look", fixedAt(1), "ball");
  d.setParam("place", "look", fixedAt(1), "shelf");
  for (const char* p : {"lift", "place"}) d.setParam(p, "hold", fixedAt(1), "ball");
  d.setParamAll("glance", fixedAt(0), "ball");
  d.setParamAll("glance", fixedAt(0), "shelf");
  return d;
}

struct ShippedCompetence {
  const char* file;
  CompetenceDesigner (*build)();
};
inline const std::vector<ShippedCompetence>& shippedCompetences() {
  static const std::vector<ShippedCompetence> v = {
      {"motions/competences/drink.json", drinkFriend},
      {"motions/competences/drink_look_forward.json", drinkLookForward},
      {"motions/competences/drink_undirected.json", drinkUndirected},
      {"motions/competences/drink_bare.json", drinkBare},
      {"motions/competences/catch.json", catchBall},
      {"motions/competences/shelf.json", shelfBall},
  };
  return v;
}

// Runs a scene to `frames` frames (all when 0) and returns the dump records.
inline std::vector<nlohmann::json> runScene(const SceneDescription& s, int frames = 0, std::optional<uint64_t> seed = {}) {
  SimulationOptions o;
  o.seed = seed;
  Simulation sim(s, o);
  const int n = frames > 0 ? std::min(frames, s.frames) : s.frames;
  std::vector<nlohmann::json> out;
  out.reserve(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    sim.timeline().goTo(f);
    out.push_back(sim.frameRecord());
  }
  return out;
}

inline glm::vec3 v3(const nlohmann::json& j) { return glm::vec3(j[0].get<float>(), j[1].get<float>(), j[2].get<float>()); }
inline glm::quat q4(const nlohmann::json& j) { return glm::quat(j[3].get<float>(), j[0].get<float>(), j[1].get<float>(), j[2].get<float>()); }

// The first frame of a dump with an event of `type` for `actor`, or -1.
inline int eventFrame(const std::vector<nlohmann::json>& dump, const std::string& type, const std::string& actor) {
  for (const auto& r : dump)
    for (const auto& e : r["events"])
      if (e["type"] == type && e.value("actor", "") == actor) return r["frame"].get<int>();
  return -1;
}

}  // namespace gp::test
