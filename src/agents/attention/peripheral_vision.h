#pragma once
// Peripheral vision and attention capture (thesis 4.4.6). Each agent scans the objects within 90
// degrees of the centre of gaze and within the actor's perception radius (through the World's
// spatial grid) for those relevant to its task - a flag or a feature, chosen by the agent that
// starts it. An object is judged once, when it enters the periphery (not re-rolled each frame):
//   0 < TTC < attention.immediate_ttc          -> an immediate request (the lower TTC wins when
//                                                several enter in one frame)
//   otherwise, with peripheral_monitor_probability -> a monitor request
//   otherwise                                  -> a place in the aware list only.
// Objects that are in view but not relevant are, when `awareOfAll`, added to the aware list.
// Requests go to the actor's attention manager through its request comm (attention_request.h).
#include <string>
#include <vector>

#include "agents/agent.h"
#include "agents/attention/attention_manager.h"
#include "agents/attention/attention_request.h"
#include "agents/scene/actor.h"
#include "world/world.h"

namespace gp {

class PeripheralVision final : public Agent {
 public:
  struct Config {
    std::string name = "periphery";  // distinguishes several agents of one actor
    enum Relevance { Flag, Feature, Any } relevance = Flag;
    std::string flag = "moving";     // Flag: person, moving, avoid or occluding
    std::string feature;             // Feature: relevant when the actor sees this feature > 0
    bool awareOfAll = true;          // irrelevant objects in view join the aware list
    double monitorInterval = 1.0;    // s, interval of the monitor requests it makes
  };
  PeripheralVision(Actor& actor, World& world, Config cfg);
  Phase phase() const override { return Phase::Perception; }
  void reset() override {
    inView_.clear();
    gazeSrc_ = GazeSource(actor_);  // every agent's comms exist by now
  }
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override { saveValue(w, inView_); }
  void loadState(StateReader& r) override { loadValue(r, inView_); }

  const std::vector<int32_t>& inView() const { return inView_; }

 private:
  bool relevant(const PhysicalObject& o) const;

  Actor& actor_;
  GazeSource gazeSrc_;
  World& world_;
  Config cfg_;
  RequestChannel channel_;
  const Comm<double>& radius_;
  const Comm<double>& immediateTtc_;
  const Comm<double>& monitorProbability_;
  std::vector<int32_t> inView_;  // sorted: the objects in the periphery last frame (judged already)
  std::vector<uint32_t> scratch_;
};

}  // namespace gp
