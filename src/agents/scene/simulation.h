#pragma once
// Simulation: a scene brought to life. Builds the timeline, the world (objects, their keys,
// launches), the actors and their agents from a SceneDescription, and produces the per-frame record
// that `geppetto simulate --dump` writes (docs/dump-format.md). The GUI, the renderer and the
// command line all use this one API.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agents/scene/actor.h"
#include "agents/timeline.h"
#include "world/event.h"
#include "world/scene_file.h"
#include "world/world.h"

namespace gp {

struct SimulationOptions {
  std::optional<uint64_t> seed;          // overrides the scene's seed
  std::vector<std::string> sets;         // "PATH=VALUE" comm overrides, applied at frame 0
  size_t cacheBudgetBytes = 0;           // 0: the timeline's default
};

class Simulation {
 public:
  // Builds everything; throws gp::Error (naming the file and what is wrong) and leaves nothing
  // half-built if the scene cannot be brought to life (a mesh that cannot be read, a bad --set).
  explicit Simulation(const SceneDescription& scene, const SimulationOptions& opts = {});
  ~Simulation();

  Timeline& timeline() { return *timeline_; }
  const Timeline& timeline() const { return *timeline_; }
  World& world() { return *world_; }
  const SceneDescription& scene() const { return scene_; }
  const std::vector<std::unique_ptr<Actor>>& actors() const { return actors_; }
  Actor* findActor(std::string_view id) const;
  EventLog& events() { return *events_; }
  const EventLog& events() const { return *events_; }

  // Applies "PATH=VALUE" to a comm (a key at `frame` for keyed comms). Throws gp::Error.
  void applySet(const std::string& assignment, int frame = 0);

  // The dump record of the frame currently shown (call timeline().goTo(f) first).
  nlohmann::json frameRecord() const;

 private:
  SceneDescription scene_;
  std::unique_ptr<Timeline> timeline_;
  std::unique_ptr<World> world_;
  std::unique_ptr<EventLog> events_;
  std::vector<std::unique_ptr<Actor>> actors_;
};

int secondsToFrame(double seconds, double fps);  // nearest frame

}  // namespace gp
