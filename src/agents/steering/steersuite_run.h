#pragma once
// Running a converted SteerSuite test case (issue 11): the scene of convertToScene brought to life
// by Simulation - every agent a walking mannequin with an attention manager, every obstacle a tall
// avoid + occluding object - steered either by the attention-based navigation (each actor's
// NavigationAgent walks its goals and avoids what attention shows it) or by DetourCrowd
// (detour_steering.h) deciding the velocities that the same NavigationAgents walk.
//
// - A goal is reached when the body's floor point is within the agent's SteerSuite radius of the
//   goal's target (SteerSuite's simple module's rule; a seekAxisAlignedBoxRegion also when inside
//   its box), goals in order; goals without a location (flow, idle, dynamic) count as reached at
//   once (no public file has them). An agent that has reached its last goal is disabled, as in
//   SteerSim: no longer measured, tested or collided with; in attention mode its body is also
//   taken out of the others' way (put 10 km off, beyond their perception) as SteerSim removes it.
//   (In detour mode it leaves the crowd, and the others' 0.1 m perception never saw it.)
// - The run stops after the first frame at which every agent is disabled, or at the time limit
//   (convertToScene's: three times the longest straight-line time at the desired speeds, at least
//   10 s), or earlier at `maxSeconds` when given.
// - Positions are the bodies' floor points sampled every frame at the scene's 20 Hz; metrics and
//   composite01 come from steersuite_metrics.h with the SteerSuite radii and obstacles.
// - The SteerSuite radius (0.5 m in every public file) is each actor's walking.body_radius: its
//   own avoidance keeps that room, and the body cylinder the other actors see has that radius.
//   In attention mode walking.planner is on: the navigation agent's global planner (Recast/Detour
//   over the static obstacles at frame 0, floor eroded by the body radius + 0.1 m) plans the way
//   round walls and pillars; attention and the reactive agents handle the other actors.
//   In detour mode each actor's attention.perception_radius is 0.1 m, which leaves its reactive
//   avoidance nothing to react to: DetourCrowd alone decides.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "agents/steering/detour_steering.h"
#include "world/steersuite/steersuite_metrics.h"
#include "world/steersuite/steersuite_scene.h"

namespace gp::steersuite {

enum class Steering { Attention, Detour };

struct RunOptions {
  Steering steering = Steering::Attention;
  std::optional<uint64_t> seed;     // the scene's seed (our keyed generator)
  double maxSeconds = 0;            // s, stop earlier than the time limit; 0 = the time limit
  bool planner = true;              // attention mode: walking.planner on (the global planner for walls)
  bool crowd = true;                // attention mode: walking.crowd_steering on (crowd steering where it is dense)
  std::ostream* dump = nullptr;     // one JSON record per frame (docs/dump-format.md) when set
  DetourSteeringParams detour;
};

struct AgentResult {
  std::string id;
  int goals = 0;                    // goals in its sequence
  int goalsReached = 0;
  bool reached = false;             // every goal
  double finishTime = 0;            // s, when it reached its last goal (0 when it did not)
  AgentMetrics metrics;
};

struct RunResult {
  ConvertedCase converted;
  std::vector<AgentResult> agents;
  Metrics metrics;
  int reached = 0;                  // agents that reached all their goals
  int frames = 0;                   // frames simulated (after frame 0)
  double simulatedSeconds = 0;
  double timeLimit = 0;             // s, the case's time limit
  bool stoppedEarly = false;        // maxSeconds cut the run before the time limit with agents still going
  double wallSeconds = 0;           // s, the stepping loop's wall time (not the scene's build)
  double microsPerActorFrame = 0;   // wall time per actor per frame, microseconds
  int navPolygons = 0;              // detour mode: polygons of its navigation mesh
  // Where the run departs from the file: an agent's radius or desired speed outside what the
  // actors can take (body_radius 0.05..2 m; the walk's speed modifier 0.25..4), one line each.
  std::vector<std::string> notes;
};

// Converts and runs the case. Throws gp::Error on bad input (see convertToScene, Simulation).
RunResult runTestCase(const ExpandedCase& c, const RunOptions& options = {});

// The goal's target on the floor, and whether it has one.
bool goalTarget(const Goal& g, glm::vec2& target);

}  // namespace gp::steersuite
