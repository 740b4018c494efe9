#pragma once
// SteerSuite's random numbers and the expansion of a test case's random regions (issue 11).
// The generator reproduces the Mersenne Twister class SteerSuite's reader owns, including its
// edited twist step, so that random placements land exactly where SteerSuite's own reader puts
// them (shared/steersuite/README.md §4). It exists only for that: every other random draw in
// Geppetto comes from the kernel's keyed generator.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "world/steersuite/steersuite_reader.h"

namespace gp::steersuite {

// A Mersenne Twister whose twist XORs the low bit (1) instead of 0x9908b0df, as SteerSuite's copy
// does. Seeding (the 1812433253 recurrence) and tempering are the standard ones.
class MTRand {
 public:
  explicit MTRand(uint32_t seed = 2) { this->seed(seed); }
  void seed(uint32_t s);
  uint32_t randInt();                          // [0, 2^32 - 1]
  double rand() { return double(randInt()) * (1.0 / 4294967295.0); }  // [0, 1], both ends included
  double rand(double n) { return rand() * n; }                          // [0, n]

 private:
  void reload();
  std::array<uint32_t, 624> state_{};
  int next_ = 0;
  int left_ = 0;
};

// One agent after expansion, in SteerSuite's output order (fixed-position agents first, then the
// randomly placed ones). Positions are in SteerSuite's x-z ground plane, y up, metres.
struct Agent {
  std::string name;           // empty for region copies
  glm::vec3 position{0.0f};   // m
  glm::vec3 direction{0.0f};  // initial heading, not normalised (as in the file) unless random
  float radius = 0;           // m
  float speed = 0;            // m/s, initial scalar speed
  std::vector<Goal> goals;    // random goal targets are left unresolved (targetIsRandom)
  bool fromRandom = false;    // position drawn by rejection sampling
  bool fromEmitter = false;   // the first agent an agentEmitter creates
  int line = 0;               // line of the element it came from
};

// One obstacle after expansion: fixed ones in file order, then region copies.
struct Obstacle {
  ObstacleSpec::Kind kind = ObstacleSpec::Box;  // never Region after expansion (copies are Box)
  Bounds bounds;              // footprint box (Box), or the bounding box of the shape
  glm::vec3 position{0.0f};   // m, Circle/OrientedBox/OrientedWall: centre of the footprint, y = base
  float radius = 0;           // m, Circle
  float height = 0;           // m, Circle
  glm::vec3 size{0.0f};       // m, OrientedBox/OrientedWall: lengths along local x, height, local z
  float thetaY = 0;           // deg, OrientedBox/OrientedWall
  double doorLocation = 0, doorRadius = 0;  // OrientedWall doorway (not cut out by our conversion)
  std::vector<glm::vec3> vertices;          // Polygon
  bool fromRegion = false;
  int line = 0;
};

struct ExpandedCase {
  TestCase source;
  std::vector<Agent> agents;       // the metric set: every agent present at the start
  std::vector<Agent> emitters;     // one initial agent per fixed-position agentEmitter
  std::vector<Obstacle> obstacles;
};

// Expands regions and random values with a generator seeded with 2, in the README's order and
// with its quirks (one shared record per obstacleRegion, fixed agents not in the placement grid).
// Throws gp::Error naming the file and the element's line when rejection sampling gives up.
ExpandedCase expandTestCase(const TestCase& tc);

// Resolves random goal targets the way SteerSim's bundled steering modules do when each agent is
// reset: a point of radius 1 that avoids obstacles (agents ignored) anywhere in SteerSim's default
// 200 m x 200 m grid centred on the origin, drawn from a second generator seeded with 2, agents in
// index order. Emitters come after the agents. The goal keeps its type; targetIsRandom is cleared.
void resolveRandomGoals(ExpandedCase& c);

// Penetration depth (m) of a disc (centre p in x-z, radius r) into an obstacle's footprint; 0 when
// apart. Shared by placement (> 0 overlaps) and the collision metric.
float obstaclePenetration(const Obstacle& o, glm::vec2 p, float r);
bool obstacleOverlaps(const Obstacle& o, glm::vec2 p, float r);

}  // namespace gp::steersuite
