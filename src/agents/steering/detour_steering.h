#pragma once
// DetourSteering (Phase::Perception): the baseline steering of issue 11. DetourCrowd (Recast's
// crowd simulator, Debian's librecast-dev) decides every steered actor's velocity each frame, and
// the actor's own NavigationAgent walks it there on the same walk generator the attention-based
// navigation uses: each frame the crowd's velocity becomes a WalkRequest (walk_request.h) to a
// short-horizon target along it, so only the decision of where to go differs between the modes.
//
// - One agent for the whole crowd (the crowd update is a joint decision). It builds a Recast
//   navigation mesh once, on its first frame, from a floor covering the actors, their goals and
//   the obstacles (plus a margin) and from the world's static avoid objects (not moving, not a
//   person), eroded by the largest actor radius.
// - Each frame: the crowd agents are moved to where the bodies really are (the walk generator,
//   not the crowd, moves them), goals reached (within the actor's radius, SteerSuite's rule) are
//   passed, the crowd is updated by dt, and each actor is sent a request: to its final goal when
//   that is within the horizon, else to the point `horizon` seconds along the crowd's velocity
//   (cut short where the navigation mesh ends), or to where it stands when the crowd's speed is
//   below `stopSpeed`. A request is re-sent every `resendFrames` frames, or at once when the
//   direction turns by more than `resendAngleDeg` or the actor stops or starts.
// - An actor that has reached its last goal leaves the crowd (as SteerSim removes a finished
//   agent) and is sent once to its last goal.
// - The reactive avoidance of the steered actors' NavigationAgents should be off (the caller's
//   job; the SteerSuite runner gives them a perception radius of 0.1 m), or the two would fight.
//
// State: the goal indices, the finished flags and the last request of each actor are saved; the
// crowd's own internal state (corridors, velocities) is not: after a restore (loadState) the crowd
// is rebuilt from the bodies' positions, so a recomputed frame may differ from the first
// computation. Sequential runs (the command line) never restore.
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "agents/agent.h"
#include "agents/navigation/walk_request.h"
#include "comms/comm.h"

namespace gp {

class Actor;
class World;

struct DetourSteeringParams {
  float horizon = 1.5f;          // s, how far ahead along the crowd's velocity the target lies, 0.1..10, default 1.5
  float minTarget = 1.0f;        // m, nearest target distance (the walk generator needs a step or two), 0.2..5, default 1
  float stopSpeed = 0.1f;        // m/s, a crowd speed below this stops the actor, 0..1, default 0.1
  int resendFrames = 5;          // frames between requests when nothing changes, 1..100, default 5
  float resendAngleDeg = 15.0f;  // deg, a turn of the crowd's velocity beyond this re-sends at once, 0..180, default 15
  float maxAcceleration = 8.0f;  // m/s^2, the crowd agents' acceleration limit, 0.1..100, default 8
  float agentHeight = 1.8f;      // m, 0.5..5, default 1.8
  float margin = 5.0f;           // m, floor beyond the actors, goals and obstacles, 0..100, default 5
  float cellSize = 0.0f;         // m, navigation mesh resolution; 0 = largest radius / 5, 0.02..1
};

// One steered actor: its goals in order (floor x, z, m), its radius and desired speed.
struct DetourActorSpec {
  Actor* actor = nullptr;
  std::vector<glm::vec2> goals;
  float radius = 0.5f;       // m, > 0
  float maxSpeed = 1.3f;     // m/s, > 0
};

class DetourSteering final : public Agent {
 public:
  // Throws gp::Error when a spec is bad (no actor, an actor without a navigation agent's
  // walk.request, a non-positive radius or speed, a non-finite goal).
  DetourSteering(World& world, std::vector<DetourActorSpec> actors, const DetourSteeringParams& p = {});
  ~DetourSteering() override;

  Phase phase() const override { return Phase::Perception; }
  void reset() override;
  void advanceFrame(const FrameContext& ctx) override;
  void saveState(StateWriter& w) const override;
  void loadState(StateReader& r) override;

  // Goals reached so far by actor i (all of them: finished).
  int goalsReached(size_t i) const { return goal_[i]; }
  bool finished(size_t i) const { return goal_[i] >= static_cast<int>(specs_[i].goals.size()); }
  int navPolygons() const { return polys_; }  // polygons of the navigation mesh (0 before frame 0)

 private:
  struct Nav;
  void build();
  void rebuildCrowd();
  void send(size_t i, glm::vec2 target, const FrameContext& ctx);

  World& world_;
  std::vector<DetourActorSpec> specs_;
  std::vector<Comm<WalkRequest>*> requests_;
  DetourSteeringParams p_;
  std::unique_ptr<Nav> nav_;
  int polys_ = 0;
  // Private state (snapshot).
  std::vector<int32_t> goal_;       // index of the goal being sought
  std::vector<int32_t> stopped_;    // the last request was a stop
  std::vector<int32_t> lastSent_;   // frame of the last request (-1 none)
  std::vector<glm::vec2> lastDir_;  // direction of the last request
  int32_t needRebuild_ = 0;
};

}  // namespace gp
