#pragma once
// Agent: a self-contained piece of behaviour that communicates through comms (thesis A.1).
// Two triggers: advanceFrame, called once when a frame is first computed (never when a cached
// frame is revisited), and paramChanged, called whenever a comm the agent subscribed to is written
// or changes (several times in one frame if several agents write it; every write is delivered, in
// order).
//
// Private state: an agent whose behaviour depends on anything besides its comms keeps that state
// restorable by snapshot - saveState/loadState write and read it into the frame cache after every
// computed frame. reset() returns it to its state before frame 0. (Snapshots rather than comms, so
// that agents keep natural data structures - request queues, plans - and a restore is one memcpy
// per agent.)
#include <cstdint>
#include <string>
#include <string_view>

#include "agents/random.h"
#include "comms/comm.h"

namespace gp {

// The frame pipeline: phases run in this order every frame; inside a phase agents run in the order
// they were added. An agent sees what earlier phases wrote this frame, and the previous frame's
// values of everything else.
enum class Phase : uint8_t {
  World,       // keyed, constant-velocity and ballistic objects move; velocities derived
  Perception,  // peripheral vision, the collision detector
  Attention,   // requests arbitrated; focus, aware list and gaze goals published
  Behaviour,   // competences, the walking hierarchy, step planning
  Motion,      // clips sampled, warped, grounded, IK; gaze applied
  Hands,       // held objects follow their end effectors
  Record,      // events and the per-frame state for the dump
  Count
};
const char* phaseName(Phase p);

struct FrameContext {
  int frame = 0;       // the frame being computed
  double time = 0.0;   // seconds: frame / fps
  double dt = 0.04;    // seconds per frame
  double fps = 25.0;   // frames per second
};

class Timeline;

class Agent {
 public:
  explicit Agent(std::string name) : name_(std::move(name)), key_(nameKey(name_)) {}
  virtual ~Agent() = default;
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  const std::string& name() const { return name_; }
  uint64_t key() const { return key_; }  // stable id derived from the name (random streams)
  uint32_t index() const { return index_; }  // position in the timeline, used as a holder id
  virtual Phase phase() const = 0;

  virtual void reset() {}
  virtual void advanceFrame(const FrameContext& ctx) = 0;
  virtual void paramChanged(CommBase& /*comm*/) {}
  virtual void saveState(StateWriter& /*w*/) const {}
  virtual void loadState(StateReader& /*r*/) {}

 protected:
  Timeline& timeline() const { return *timeline_; }
  // A random stream private to this agent; `stream` separates independent uses.
  RandomStream random(std::string_view stream) const;

 private:
  friend class Timeline;
  std::string name_;
  uint64_t key_;
  Timeline* timeline_ = nullptr;
  uint32_t index_ = 0;
};

}  // namespace gp
