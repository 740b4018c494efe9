#pragma once
// The reactive walking agents' geometry (thesis 6.3), as pure functions the navigation agent calls:
//  * frontal or side-on (6.3.1): frontal when the obstacle's velocity points back at the actor
//    (within kFrontalAngleDeg of 180 degrees from its forward) or, for a still obstacle, when its
//    bearing is within 45 degrees of the forward; side-on otherwise;
//  * which side to walk around (6.3.1): behind a moving obstacle (against its velocity's component
//    across the actor's heading), else the shorter way (the side the obstacle's centre is not on),
//    else - centres nearly aligned - a random side with a bias to the right;
//  * the detour: control points beside the obstacle where the actor will meet it, far enough out
//    for the body, the obstacle's half-width and a clearance;
//  * the miss distance of two straight-line motions, which confirms a predicted collision (the
//    constant-bearing test alone also flags objects that will pass just beside the body).
// Floor vectors are (x, z) in metres; +x is the actor's left when it faces +z. Sides: +1 left,
// -1 right.
#include <array>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace gp {

constexpr float kFrontalAngleDeg = 45.0f;  // deg: how close to head-on a moving obstacle counts as frontal
constexpr float kStillSpeed = 0.1f;        // m/s: an obstacle slower than this counts as still
constexpr float kAlignedWidth = 0.05f;     // m: centres closer than this across the heading are "aligned"

// An obstacle's footprint on the floor: an oriented rectangle.
struct Footprint {
  glm::vec2 centre{0.0f};     // m, world (x, z)
  glm::vec2 halfSize{0.5f};   // m, half width along the object's x and z axes
  float yaw = 0.0f;           // rad, the object's heading
  // Half the footprint's extent along unit direction `d` (its support half-width).
  float halfWidthAlong(glm::vec2 d) const;
  // Distance from `p` to the rectangle (0 inside).
  float distanceTo(glm::vec2 p) const;
};
Footprint footprintOf(glm::vec3 position, const glm::quat& orientation, glm::vec3 bboxMin, glm::vec3 bboxMax);

enum class CollisionKind { Frontal, SideOn };
// forward: the actor's heading (unit); toObstacle: obstacle centre minus actor; obstacleVelocity m/s.
CollisionKind classifyCollision(glm::vec2 forward, glm::vec2 toObstacle, glm::vec2 obstacleVelocity);

// The side to pass on. `randomDraw` in [0, 1) decides a tie: right when below rightBias.
int chooseSide(glm::vec2 forward, glm::vec2 toObstacle, glm::vec2 obstacleVelocity, float rightBias, double randomDraw);

// Closest approach of two points moving at constant velocity: the time (s, clamped >= 0) and the
// distance (m) then. Relative position r (obstacle - actor), relative velocity v.
struct Approach {
  float time = 0.0f;
  float distance = 0.0f;
};
Approach closestApproach(glm::vec2 r, glm::vec2 v);

// Detour control points (up to two): beside the obstacle's footprint, at the place along the
// heading where the actor meets it, `side` of it, offset by the footprint's half-width across the
// heading plus `bodyRadius` plus `clearance`. Deep obstacles (more than 0.6 m along the heading) get
// a point at their near and far ends; others one point beside the centre.
struct Detour {
  std::array<glm::vec2, 2> points{};
  int count = 0;
};
Detour detourPoints(glm::vec2 actor, glm::vec2 forward, const Footprint& obstacleAtMeeting, int side, float bodyRadius,
                    float clearance);

// Two walkers stopped for each other, each waiting for the other to cross its path (the resume
// rule "start again when it has passed" can then never fire): which one goes first. The one nearer
// the point where their facing lines cross has priority (it would have reached it first); the
// other waits for it to pass. Distances within kPriorityTie of each other are a tie, decided by
// `meFirstOnTie` (the two sides must pass opposite values, e.g. the lower object index first).
// Lines crossing behind either walker, or nearly parallel ones (sine below 0.2), do not meet ahead
// of both: the actor goes (round the other, as round any still obstacle).
constexpr float kPriorityTie = 0.1f;  // m
bool goesFirst(glm::vec2 me, glm::vec2 myForward, glm::vec2 other, glm::vec2 otherForward, bool meFirstOnTie);

}  // namespace gp
