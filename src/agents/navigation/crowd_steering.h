#pragma once
// Crowd steering (beyond the thesis; issue 11's dense crowds): the heading a walker takes when
// several bodies are close round it at once. The thesis's walking agents judge one obstacle at a
// time (6.3) and its author notes that dense scenes need more; in SteerSuite's crowds every actor
// was stopped for or walking round one neighbour into the next, and the crowds gridlocked.
//
// The choice is a sampled velocity-obstacle test over every body the actor is aware of, in the
// manner of DetourCrowd's obstacle avoidance (and of RVO2): each candidate heading at the walk's
// speed, and standing still, is scored by how far it is from the way on, how far from the present
// velocity, and how soon it would bring the actor within reach of a neighbour (each neighbour
// taken to keep its seen velocity; a walking person to take half the avoiding, reciprocally), and
// the lowest score wins. The walk generator can steer and stop but not change its speed, so the
// candidates are headings and "stop", not speeds.
//
// Pure functions: the navigation agent gathers the neighbours from its aware list and the walls
// from its planner, and walks the choice (navigation_agent.h). Floor vectors are (x, z) in metres;
// angles are measured like rotateYaw's (positive turns from +z towards +x, the actor's left).
#include <functional>
#include <span>

#include <glm/glm.hpp>

#include "agents/navigation/obstacle_avoidance.h"

namespace gp {

// A body round the actor: a disc moving at a constant velocity.
struct CrowdNeighbour {
  glm::vec2 position{0.0f};  // m, world (x, z)
  glm::vec2 velocity{0.0f};  // m/s, as the actor sees it
  float radius = 0.2f;       // m, > 0
  bool reciprocal = false;   // a walker that avoids too: it is expected to take half the avoiding
};

struct CrowdSteeringParams {
  float horizon = 2.5f;       // s, 0.5..10: how far ahead contacts are looked for
  float room = 0.05f;         // m, 0..1: gap kept beyond the two bodies' edges
  float wayWeight = 2.0f;     // 0..10: weight of the departure from the way on (speed-normalised)
  float currentWeight = 0.75f;  // 0..10: weight of the change from the present velocity
  float contactWeight = 2.5f;   // 0..10: weight of the soonest contact, as 1 / (0.1 + t / horizon)
  float rightWeight = 0.05f;    // 0..1: small cost of turning left rather than right (people keep right)
  int steps = 10;             // 2..50: samples of the horizon for footprints and walls
};

struct CrowdChoice {
  bool stop = false;          // standing still scored best
  float angle = 0.0f;         // rad, the chosen heading's turn from the way on (0 when stopping)
  glm::vec2 heading{0.0f};    // unit, world (the way on when stopping)
  float clearTime = 0.0f;     // s, until the chosen motion's first contact (horizon: none seen)
  float cost = 0.0f;
};

// Candidate turns from the way on, rad: 0, then pairs right and left out to 135 degrees.
std::span<const float> crowdCandidateAngles();

// Seconds until a disc at `r` (neighbour minus actor) with relative velocity `v` (neighbour's
// motion as seen from the actor: actor's minus neighbour's) comes within `reach` of the actor:
// 0 when already inside and going deeper, `horizon` when never within it (or leaving it).
float crowdContactTime(glm::vec2 r, glm::vec2 v, float reach, float horizon);

// The heading (or a stop) for a walker at `at` of radius `radius`, whose way on is `way` (unit),
// walking at `speed` (m/s, > 0) with present velocity `velocity`. `footprints` are still or slow
// obstacles (boxes: walls, pillars) given as oriented rectangles, with their velocities; `walkable`
// (may be empty) says whether a floor point is on the planner's floor.
CrowdChoice chooseCrowdHeading(glm::vec2 at, float radius, glm::vec2 way, float speed, glm::vec2 velocity,
                               std::span<const CrowdNeighbour> neighbours, std::span<const Footprint> footprints,
                               std::span<const glm::vec2> footprintVelocities, const std::function<bool(glm::vec2)>& walkable,
                               const CrowdSteeringParams& params = {});

}  // namespace gp
