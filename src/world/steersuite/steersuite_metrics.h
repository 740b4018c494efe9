#pragma once
// SteerSuite's per-agent metrics and the composite01 score (issue 11), computed from recorded
// trajectories exactly as shared/steersuite/README.md §6 defines them:
// - collisions c_i: contact episodes, one per distinct object overlapped by more than 0.001 m
//   (agent-agent counted for each of the two agents); an episode ends on a frame where that
//   object is nearby with penetration <= 0.001 m; episodes open at the end count;
// - time t_i: dt summed over the frames the agent is enabled;
// - energy e_i: the sum over those frames of 0.5 |v|^2 with v = (position change since the
//   previous frame) / dt, unit mass, NOT multiplied by dt (it grows with the frame rate);
// - composite01 = mean over agents of 50 c_i + t_i + e_i (0 when there are no agents).
// Frame 0 is the initial state and is not measured. Only enabled agents are measured, tested and
// collided with (a disabled agent has left SteerSim's grid, as online).
#include <glm/glm.hpp>
#include <vector>

#include "world/steersuite/steersuite_random.h"

namespace gp::steersuite {

// Recorded motion: frames[k][i] is agent i's ground position (x, z) at frame k (frame 0 = start),
// enabled[k][i] whether it was enabled in frame k. Sampled every dt seconds.
struct Trajectories {
  double dt = 0.05;                             // s, SteerSim's 20 frames/s
  std::vector<float> radii;                     // m, one per agent
  std::vector<std::vector<glm::vec2>> frames;   // [frame][agent], metres
  std::vector<std::vector<bool>> enabled;       // [frame][agent]
};

struct AgentMetrics {
  int collisions = 0;       // contact episodes
  double time = 0;          // s
  double energy = 0;        // sum of 0.5 |v|^2 per frame, (m/s)^2
  double score() const { return 50.0 * collisions + time + energy; }
};

struct Metrics {
  std::vector<AgentMetrics> agents;
  double meanCollisions = 0, meanTime = 0, meanEnergy = 0;  // the three averages, in that order
  double composite01 = 0;   // 50 mean(c) + mean(t) + mean(e)
};

inline constexpr float kPenetrationThreshold = 0.001f;  // m, contact counts above this

// Throws gp::Error when the recording is inconsistent (sizes differ, dt <= 0, non-finite values).
Metrics computeMetrics(const Trajectories& t, const std::vector<Obstacle>& obstacles);

}  // namespace gp::steersuite
