#pragma once
// Shared helpers for the navigation tests: run a scene and read its dump records the way a user of
// `geppetto simulate --dump` would.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agents/scene/simulation.h"
#include "world/scene_file.h"

namespace gp::navtest {

// True in the AddressSanitizer + UBSan build (GEPPETTO_SANITIZE), where a scene runs about ten times
// slower: the statistical scene tests then run a few seeds with their per-run checks only.
#ifdef GEPPETTO_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

inline SceneDescription sceneFile(const std::string& name) {
  return loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/" + name);
}

// The dump records of frames [0, frames) (all of the scene when frames < 0).
inline std::vector<nlohmann::json> run(Simulation& sim, int frames = -1) {
  const int n = frames < 0 ? sim.timeline().length() : std::min(frames, sim.timeline().length());
  std::vector<nlohmann::json> out;
  out.reserve(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    sim.timeline().goTo(f);
    out.push_back(sim.frameRecord());
  }
  return out;
}

struct EventAt {
  int frame;
  double time;
  nlohmann::json event;
};
// Every event of `type` for `actor` ("" = any actor).
inline std::vector<EventAt> events(const std::vector<nlohmann::json>& recs, const std::string& type,
                                   const std::string& actor = "") {
  std::vector<EventAt> out;
  for (const auto& r : recs)
    for (const auto& e : r["events"])
      if (e.value("type", "") == type && (actor.empty() || e.value("actor", "") == actor))
        out.push_back(EventAt{r["frame"].get<int>(), r["time"].get<double>(), e});
  return out;
}

inline glm::vec3 rootOf(const nlohmann::json& rec, const std::string& actor) {
  const auto& a = rec["actors"][actor]["root"];
  return {a[0].get<float>(), a[1].get<float>(), a[2].get<float>()};
}

inline std::string focusObject(const nlohmann::json& rec, const std::string& actor) {
  const auto& a = rec["actors"][actor];
  if (!a.contains("focus") || a["focus"].is_null() || !a["focus"].contains("object")) return "";
  return a["focus"]["object"].get<std::string>();
}

// The "attention first" rule of issue 6: each walk_around, step_over, stop_for and speed_up_for
// event for an object is preceded, within 3 s, by a fixation of that object AND its
// collision_predicted event, or by its imminent_in_path event. Returns the violations as text.
inline std::vector<std::string> attentionFirstViolations(const std::vector<nlohmann::json>& recs) {
  std::vector<std::string> bad;
  for (size_t i = 0; i < recs.size(); ++i) {
    for (const auto& e : recs[i]["events"]) {
      const std::string type = e.value("type", "");
      if (type != "walk_around" && type != "step_over" && type != "stop_for" && type != "speed_up_for") continue;
      const std::string actor = e.value("actor", ""), object = e.value("object", "");
      const double t = recs[i]["time"].get<double>();
      bool fixated = false, predicted = false, imminent = false;
      for (size_t k = i + 1; k-- > 0;) {
        if (t - recs[k]["time"].get<double>() > 3.0 + 1e-9) break;
        if (focusObject(recs[k], actor) == object) fixated = true;
        for (const auto& p : recs[k]["events"]) {
          if (p.value("actor", "") != actor || p.value("object", "") != object) continue;
          if (p.value("type", "") == "collision_predicted") predicted = true;
          if (p.value("type", "") == "imminent_in_path") imminent = true;
        }
      }
      if (!((fixated && predicted) || imminent))
        bad.push_back(actor + " " + type + " " + object + " at " + std::to_string(t) + " s: fixated " +
                      std::to_string(fixated) + ", predicted " + std::to_string(predicted));
    }
  }
  return bad;
}

inline int bumps(const std::vector<nlohmann::json>& recs, const std::string& actor = "") {
  return static_cast<int>(events(recs, "bump", actor).size());
}

}  // namespace gp::navtest
