#pragma once
// Overlays: what the viewer and `geppetto render` draw over the scene to show an actor's mind at
// the current frame (issue 8): its gaze ray and focus of attention, its periphery, the objects it
// is aware of, its path spline and planned footfall, the collisions it has detected. Pure data from
// the Simulation's comms and agents (no GL), so tests check each against its source.
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace gp {

class Simulation;

struct ActorOverlays {
  std::string actor;
  // Gaze ray: from the point between the eyes to the fixation point (the focus of attention).
  bool gaze = false;
  glm::vec3 eyes{0.0f}, focus{0.0f};  // m, world
  int32_t focusObject = -1;           // object index of the focus, or -1
  // Periphery (4.4.6): the cone the peripheral vision agents scan.
  bool periphery = false;
  glm::vec3 gazeDir{0, 0, 1};      // unit, world
  float peripheryHalfAngleDeg = 0;  // deg
  float perceptionRadius = 0;       // m
  std::vector<int32_t> aware;       // object indices of the aware list
  // Path (chapter 6): the walk generator's spline sampled along its parameter, on the floor, and
  // where the swinging foot will land; empty while standing.
  std::vector<glm::vec3> path;      // m, world (y = 0)
  std::vector<glm::vec3> footfalls; // m, world (y = 0)
  // Objects the actor has detected a collision with this frame (collision_predicted,
  // imminent_in_path) or is stopping or speeding up for.
  std::vector<int32_t> collisions;
  // Where the contact arguments of the competence being run are (5.3: where the hands will go),
  // while the actor walks to its place or runs it.
  std::vector<glm::vec3> contacts;  // m, world
};

// Samples per unit of spline parameter (one destination to the next).
inline constexpr int kPathSamplesPerSegment = 16;

// The overlays of every actor at the frame the Simulation's timeline shows.
std::vector<ActorOverlays> overlaysAt(const Simulation& sim);

}  // namespace gp
