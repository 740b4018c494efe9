// The global planner (Recast/Detour over the static geometry): a path through the flat's doorway
// that keeps the agent radius from every wall and piece of furniture, unreachable goals reported,
// the world's static avoid objects taken (moving ones left out), deterministic, and fast to build.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "agents/navigation/global_planner.h"
#include "comms/error.h"
#include "world/scene_file.h"
#include "world/world.h"

namespace gp {
namespace {

struct Footprint {
  std::string id;
  glm::vec2 lo, hi;  // axis-aligned (the flat's boxes have yaw 0)
};

// Distance from the floor segment ab to a rectangle (0 when they meet).
float segmentToRect(glm::vec2 a, glm::vec2 b, const Footprint& r) {
  float best = 1e9f;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    const glm::vec2 p = a + (b - a) * (static_cast<float>(i) / n);
    const glm::vec2 d = glm::max(glm::max(r.lo - p, p - r.hi), glm::vec2(0.0f));
    best = std::min(best, glm::length(d));
  }
  return best;
}

struct Flat {
  SceneDescription scene;
  std::vector<NavObstacle> obstacles;
  std::vector<Footprint> boxes;
  glm::vec2 start, goal;
  Footprint door;  // the doorway's gap in the dividing wall
};

Flat loadFlat() {
  Flat f;
  f.scene = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/nav_flat.json");
  for (const auto& o : f.scene.objects) {
    if (std::find(o.flags.begin(), o.flags.end(), "avoid") == o.flags.end()) continue;
    EXPECT_EQ(o.shape.kind, ShapeDesc::Box) << o.id;
    EXPECT_EQ(o.yaw, 0.0) << o.id;
    f.obstacles.push_back(NavObstacle::box(o.id, o.position, o.shape.box, static_cast<float>(o.yaw)));
    const glm::vec2 c(o.position.x, o.position.z), h(0.5f * o.shape.box.x, 0.5f * o.shape.box.z);
    f.boxes.push_back({o.id, c - h, c + h});
  }
  const auto& a = f.scene.actors.at(0);
  f.start = {a.position.x, a.position.z};
  f.goal = {a.destinations.back().x, a.destinations.back().z};
  // The gap between the two halves of the dividing wall.
  Footprint l{}, r{};
  for (const auto& b : f.boxes) {
    if (b.id == "wall_middle_left") l = b;
    if (b.id == "wall_middle_right") r = b;
  }
  f.door = {"door", {l.hi.x, l.lo.y}, {r.lo.x, r.hi.y}};
  return f;
}

TEST(GlobalPlanner, FlatPathGoesThroughTheDoorwayKeepingTheRadius) {
  const Flat f = loadFlat();
  ASSERT_GE(f.boxes.size(), 10u);
  EXPECT_NEAR(f.door.hi.x - f.door.lo.x, 1.6f, 1e-4f);
  GlobalPlannerParams p;
  p.agentRadius = 0.3f;
  const auto t0 = std::chrono::steady_clock::now();
  const GlobalPlanner g = GlobalPlanner::build(f.obstacles, p);
  const double buildS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const PlannedPath path = g.findPath(f.start, f.goal);
  std::printf("flat: %zu obstacles, %d polygons, built in %.1f ms; path %.2f m:", f.obstacles.size(), g.polygons(),
              1e3 * buildS, path.length);
  for (const auto& q : path.waypoints) std::printf(" (%.2f, %.2f)", q.x, q.y);
  std::printf("\n");
  ASSERT_TRUE(path.reached) << path.reason;
  ASSERT_GE(path.waypoints.size(), 3u);  // at least one corner: the straight line is blocked
  EXPECT_NEAR(glm::length(path.waypoints.front() - f.start), 0.0f, 1e-3f);
  EXPECT_NEAR(glm::length(path.waypoints.back() - f.goal), 0.0f, 1e-3f);
  EXPECT_GT(path.length, glm::length(f.goal - f.start) + 0.3f);  // a detour
  // It crosses the dividing wall's line (z = 4) once, inside the doorway.
  int crossings = 0;
  const float wz = 0.5f * (f.door.lo.y + f.door.hi.y);
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const glm::vec2 a = path.waypoints[i - 1], b = path.waypoints[i];
    if ((a.y - wz) * (b.y - wz) < 0) {
      ++crossings;
      const float x = a.x + (b.x - a.x) * (wz - a.y) / (b.y - a.y);
      EXPECT_GT(x, f.door.lo.x + p.agentRadius - 0.01f);
      EXPECT_LT(x, f.door.hi.x - p.agentRadius + 0.01f);
    }
  }
  EXPECT_EQ(crossings, 1);
  // Every segment keeps the agent's radius from every wall and piece of furniture (2 cm for the
  // test's own sampling of the segments).
  float closest = 1e9f;
  std::string closestId;
  for (size_t i = 1; i < path.waypoints.size(); ++i)
    for (const auto& b : f.boxes) {
      const float d = segmentToRect(path.waypoints[i - 1], path.waypoints[i], b);
      if (d < closest) {
        closest = d;
        closestId = b.id;
      }
    }
  std::printf("flat: closest approach %.3f m (to %s)\n", closest, closestId.c_str());
  EXPECT_GE(closest, p.agentRadius - 0.02f) << closestId;
  EXPECT_LT(buildS, 0.5);
}

TEST(GlobalPlanner, ShippedFlatScenesAreConsistent) {
  // nav_flat.json: the straight line to the television runs into the dividing wall (so the reactive
  // agents alone fail). nav_flat_waypoint.json: the same flat with the hand-placed point in the
  // doorway, from which both straight legs keep clear of every box; nav_flat_planner.json: the
  // planner switched on and no hand-placed point.
  const Flat f = loadFlat();
  float wall = 1e9f;
  for (const auto& b : f.boxes)
    if (b.id == "wall_middle_left") wall = segmentToRect(f.start, f.goal, b);
  EXPECT_EQ(wall, 0.0f);
  const SceneDescription w = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/nav_flat_waypoint.json");
  const SceneDescription pl = loadScene(std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/nav_flat_planner.json");
  ASSERT_EQ(w.actors.at(0).destinations.size(), 2u);
  ASSERT_EQ(pl.actors.at(0).destinations.size(), 1u);
  EXPECT_EQ(pl.actors.at(0).walking.value("planner", false), true);
  EXPECT_EQ(f.scene.actors.at(0).walking.value("planner", true), false);
  EXPECT_EQ(w.actors.at(0).walking.value("planner", true), false);
  const glm::vec2 disc(w.actors[0].destinations[0].x, w.actors[0].destinations[0].z);
  EXPECT_GT(disc.x, f.door.lo.x + 0.3f);
  EXPECT_LT(disc.x, f.door.hi.x - 0.3f);
  const GlobalPlanner g = GlobalPlanner::build(f.obstacles);
  EXPECT_TRUE(g.walkable(disc));
  EXPECT_TRUE(g.findPath(f.start, disc).reached);
  for (const auto& b : f.boxes) {
    EXPECT_GE(segmentToRect(f.start, disc, b), 0.3f) << b.id;
    EXPECT_GE(segmentToRect(disc, f.goal, b), 0.3f) << b.id;
  }
}

TEST(GlobalPlanner, WiderAgentCannotPassTheDoor) {
  // A 0.8 m radius does not fit the 1.6 m opening: the goal is reported unreachable, not walked through.
  const Flat f = loadFlat();
  GlobalPlannerParams p;
  p.agentRadius = 0.8f;
  const GlobalPlanner g = GlobalPlanner::build(f.obstacles, p);
  // The goal: open floor in the northern room (at least 1.7 m from everything), walkable for it.
  const glm::vec2 goal(-1.5f, 5.8f);
  EXPECT_TRUE(g.walkable(goal));
  const PlannedPath path = g.findPath(f.start, goal);
  EXPECT_FALSE(path.reached);
  EXPECT_NE(path.reason.find("cannot be reached"), std::string::npos) << path.reason;
  ASSERT_FALSE(path.waypoints.empty());
  EXPECT_LT(path.waypoints.back().y, 4.0f);  // the nearest point it can reach is on the start's side
}

TEST(GlobalPlanner, UnreachableAndBlockedGoalsAreReported) {
  // A closed box room: its inside is walkable but not connected to the outside.
  std::vector<NavObstacle> obs = {
      NavObstacle::box("n", {0, 0, 3}, {4.2f, 2, 0.2f}),  NavObstacle::box("s", {0, 0, -1}, {4.2f, 2, 0.2f}),
      NavObstacle::box("e", {2, 0, 1}, {0.2f, 2, 4.2f}),  NavObstacle::box("w", {-2, 0, 1}, {0.2f, 2, 4.2f}),
      NavObstacle::box("pillar", {6, 0, 6}, {2, 2, 2})};
  const GlobalPlanner g = GlobalPlanner::build(obs);
  const PlannedPath in = g.findPath({6, -3}, {0, 1});
  EXPECT_FALSE(in.reached);
  EXPECT_NE(in.reason.find("goal (0.00, 1.00) cannot be reached"), std::string::npos) << in.reason;
  const PlannedPath pillar = g.findPath({6, -3}, {6, 6});  // the middle of a 2 m pillar
  EXPECT_FALSE(pillar.reached);
  EXPECT_TRUE(pillar.waypoints.empty());
  EXPECT_NE(pillar.reason.find("goal (6.00, 6.00) has no walkable floor"), std::string::npos) << pillar.reason;
  const PlannedPath from = g.findPath({6, 6}, {6, -3});
  EXPECT_NE(from.reason.find("start (6.00, 6.00)"), std::string::npos) << from.reason;
  EXPECT_FALSE(g.walkable({6, 6}));
  EXPECT_FALSE(g.walkable({2.3f, 1}));  // 0.2 m from the wall's face: inside the agent radius
  EXPECT_TRUE(g.walkable({3, 1}));
  EXPECT_THROW(g.findPath({NAN, 0}, {1, 1}), Error);
}

TEST(GlobalPlanner, BadInputThrows) {
  GlobalPlannerParams p;
  p.agentRadius = -1;
  EXPECT_THROW(GlobalPlanner::build({}, p), Error);
  NavObstacle bad = NavObstacle::box("bad", {0, 0, 0}, {1, 1, 1});
  bad.vertices[3].x = INFINITY;
  EXPECT_THROW(GlobalPlanner::build({bad}), Error);
  NavObstacle idx = NavObstacle::box("idx", {0, 0, 0}, {1, 1, 1});
  idx.indices.back() = 99;
  try {
    GlobalPlanner::build({idx});
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'idx'"), std::string::npos) << e.what();
  }
  GlobalPlannerParams huge;
  huge.useBounds = true;
  huge.boundsMin = glm::vec2(-1e5f);
  huge.boundsMax = glm::vec2(1e5f);
  EXPECT_THROW(GlobalPlanner::build({}, huge), Error);
}

TEST(GlobalPlanner, FromWorldTakesStaticAvoidObjectsAndIsDeterministic) {
  // Two walls with a gap on the right; a car (moving) parked in the gap must not close it, and an
  // actor's body (person) must not either.
  Timeline t{{.length = 2}};
  World w{t};
  auto add = [&](const std::string& id, glm::vec3 size, glm::vec3 pos, ObjectFlags fl) {
    PhysicalObject& o = w.addObject(id, makeBox(size), fl);
    o.position.setKey(0, pos);
    return &o;
  };
  add("left", {6, 2.5f, 0.2f}, {-1, 0, 4}, {.avoid = true, .occluding = true});
  add("right", {2, 2.5f, 0.2f}, {5, 0, 4}, {.avoid = true, .occluding = true});
  add("car", {1.8f, 1.4f, 1.0f}, {3, 0, 4}, {.moving = true, .avoid = true});
  add("bob", {0.5f, 1.8f, 0.5f}, {3, 0, 5}, {.person = true, .moving = true, .avoid = true});
  add("glass", {20, 2, 0.1f}, {0, 0, 8}, {});  // neither avoid nor occluding: ignored
  w.addAgents();
  t.goTo(0);
  const auto obs = GlobalPlanner::staticObstacles(w);
  ASSERT_EQ(obs.size(), 2u);
  const GlobalPlanner g = GlobalPlanner::fromWorld(w);
  const PlannedPath a = g.findPath({0, 0}, {0, 9});
  ASSERT_TRUE(a.reached) << a.reason;
  bool throughGap = false;
  for (size_t i = 1; i < a.waypoints.size(); ++i) {
    const glm::vec2 p = a.waypoints[i - 1], q = a.waypoints[i];
    if ((p.y - 4) * (q.y - 4) < 0) {
      const float x = p.x + (q.x - p.x) * (4 - p.y) / (q.y - p.y);
      throughGap = x > 2.0f + 0.29f && x < 4.0f - 0.29f;
    }
  }
  EXPECT_TRUE(throughGap);
  // The same input gives the same path, bit for bit.
  const GlobalPlanner g2 = GlobalPlanner::fromWorld(w);
  const PlannedPath b = g2.findPath({0, 0}, {0, 9});
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]);
}

}  // namespace
}  // namespace gp
