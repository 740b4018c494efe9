#pragma once
// Converting an expanded SteerSuite test case into a Geppetto scene (issue 11). SteerSuite's
// ground is the x-z plane with +y up, in metres, like ours, so positions carry over unchanged.
//
// - Every agent (and each emitter's first agent) becomes an actor `agent<N>` (`emitter<N>`) in
//   SteerSuite's agent order, standing at its position, facing its initial heading: a heading
//   (hx, hz) is yaw = atan2(hx, hz) degrees in our convention (forward +z, yaw from +z towards +x).
// - Its destinations are the goal sequence's targets in order (seekStaticTarget and
//   fleeStaticTarget locations, a seekAxisAlignedBoxRegion's targetLocation; goal types without a
//   location give none). Random targets are resolved first (resolveRandomGoals).
// - The largest desiredSpeed of its goals is written as walking.max_speed (m/s), the walking
//   parameter that caps the actor's speed as SteerSuite's desired speed caps its agents'. The
//   per-goal speeds and the disc radius (no scene field holds them) stay in SteerActorInfo.
// - Every obstacle becomes a tall "avoid" + "occluding" object `obstacle<N>`: a box for an
//   axis-aligned or oriented box (yaw = thetaY), a cylinder for a circle. SteerSuite obstacles are
//   walls and pillars, never stepped over, and their height never matters there (forest.xml's
//   boundary walls have zero height), so every object is at least `minObstacleHeight` tall.
//   A polygon becomes its bounding box; an oriented wall's doorway is not cut out.
// - The first suggested camera view becomes the camera "suggested" (further views "suggested<N>").
#include <string>
#include <vector>

#include "world/scene_file.h"
#include "world/steersuite/steersuite_random.h"

namespace gp::steersuite {

struct ConvertOptions {
  double fps = 20;                 // frames/s; SteerSim's fixed rate, so metrics sample at 20 Hz
  double timeLimitFactor = 3;      // scene length = this x the longest straight-line time at the desired speed
  double minLength = 10;           // s, floor of the scene length
  double minObstacleHeight = 2.5;  // m, taller than any actor, so obstacles are walls and pillars
  uint64_t seed = 1;               // the scene's seed (our keyed generator; SteerSuite's placements are fixed)
};

// What the scene cannot hold about an actor, in the actors' order.
struct SteerActorInfo {
  std::string id;
  float radius = 0;                   // m, SteerSuite's disc radius: the body radius for collisions
  float initialSpeed = 0;             // m/s
  std::vector<float> desiredSpeeds;   // m/s, one per goal
  std::vector<Goal> goals;            // as expanded and resolved
  bool inMetricSet = true;            // every agent present at the start
};

struct ConvertedCase {
  SceneDescription scene;
  std::vector<SteerActorInfo> actors;
  double timeLimit = 0;               // s, = scene.length()
};

// Resolves random goals (on a copy) and builds the scene. Throws gp::Error naming the file and
// line of an agent whose position or goal cannot be represented (beyond the scene's limits).
ConvertedCase convertToScene(const ExpandedCase& c, const ConvertOptions& options = {});

// yaw (deg) for a SteerSuite heading (hx, hz); 0 for a zero heading.
double headingToYaw(float hx, float hz);

}  // namespace gp::steersuite
