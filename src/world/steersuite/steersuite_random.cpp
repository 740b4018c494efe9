#include "world/steersuite/steersuite_random.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "comms/error.h"

namespace gp::steersuite {

// ---------------------------------------------------------------------------------------------
// MTRand

namespace {
constexpr int kN = 624, kM = 397;
inline uint32_t mixBits(uint32_t u, uint32_t v) { return (u & 0x80000000u) | (v & 0x7fffffffu); }
// SteerSuite's edited twist: the conditional term is the low bit itself (1), not 0x9908b0df.
inline uint32_t twist(uint32_t m, uint32_t s0, uint32_t s1) { return m ^ (mixBits(s0, s1) >> 1) ^ (s1 & 1u); }
}  // namespace

void MTRand::seed(uint32_t s) {
  state_[0] = s;
  for (uint32_t i = 1; i < kN; ++i) state_[i] = 1812433253u * (state_[i - 1] ^ (state_[i - 1] >> 30)) + i;
  reload();
}

void MTRand::reload() {
  int i = 0;
  for (; i < kN - kM; ++i) state_[i] = twist(state_[i + kM], state_[i], state_[i + 1]);
  for (; i < kN - 1; ++i) state_[i] = twist(state_[i + kM - kN], state_[i], state_[i + 1]);
  state_[kN - 1] = twist(state_[kM - 1], state_[kN - 1], state_[0]);
  left_ = kN;
  next_ = 0;
}

uint32_t MTRand::randInt() {
  if (left_ == 0) reload();
  --left_;
  uint32_t y = state_[next_++];
  y ^= y >> 11;
  y ^= (y << 7) & 0x9d2c5680u;
  y ^= (y << 15) & 0xefc60000u;
  return y ^ (y >> 18);
}

// ---------------------------------------------------------------------------------------------
// Geometry in the x-z plane, in float like SteerSuite's.

namespace {

bool boxOverlapsCircle(float xmin, float xmax, float zmin, float zmax, glm::vec2 c, float r) {
  xmin -= c.x, xmax -= c.x, zmin -= c.y, zmax -= c.y;
  const float dx = xmax < 0 ? -xmax : (xmin > 0 ? xmin : 0.0f);
  const float dz = zmax < 0 ? -zmax : (zmin > 0 ? zmin : 0.0f);
  if (dx == 0 && dz == 0) return true;  // centre inside (or on) the box
  if (dz == 0) return dx < r;
  if (dx == 0) return dz < r;
  return dx * dx + dz * dz < r * r;
}

float boxPenetration(float xmin, float xmax, float zmin, float zmax, glm::vec2 c, float r) {
  xmin -= c.x, xmax -= c.x, zmin -= c.y, zmax -= c.y;
  const float dx = xmax < 0 ? -xmax : (xmin > 0 ? xmin : 0.0f);
  const float dz = zmax < 0 ? -zmax : (zmin > 0 ? zmin : 0.0f);
  if (dx == 0 && dz == 0) return r;
  const float p = r - std::sqrt(dx * dx + dz * dz);
  return p > 0 ? p : 0.0f;
}

bool circleOverlapsCircle(glm::vec2 a, float ra, glm::vec2 b, float rb) {
  const glm::vec2 d = b - a;
  const float t = ra + rb;
  return d.x * d.x + d.y * d.y < t * t;
}

// p in the oriented box's local frame (inverse of x' = x cos + z sin, z' = z cos - x sin).
glm::vec2 toLocal(const Obstacle& o, glm::vec2 p) {
  const double th = o.thetaY * M_PI / 180.0;
  const double c = std::cos(th), s = std::sin(th);
  const double x = p.x - o.position.x, z = p.y - o.position.z;
  return {static_cast<float>(x * c - z * s), static_cast<float>(x * s + z * c)};
}

Bounds footprintBounds(const Obstacle& o) {
  Bounds b;
  switch (o.kind) {
    case ObstacleSpec::Circle:
      b = {o.position.x - o.radius, o.position.x + o.radius, o.position.y, o.position.y + o.height,
           o.position.z - o.radius, o.position.z + o.radius};
      break;
    case ObstacleSpec::OrientedBox:
    case ObstacleSpec::OrientedWall: {
      const double th = o.thetaY * M_PI / 180.0;
      const double c = std::cos(th), s = std::sin(th);
      b = {1e30f, -1e30f, o.position.y, o.position.y + o.size.y, 1e30f, -1e30f};
      for (int i = 0; i < 4; ++i) {
        const double lx = (i & 1 ? 0.5 : -0.5) * o.size.x, lz = (i & 2 ? 0.5 : -0.5) * o.size.z;
        const float x = static_cast<float>(o.position.x + lx * c + lz * s);
        const float z = static_cast<float>(o.position.z + lz * c - lx * s);
        b.xmin = std::min(b.xmin, x), b.xmax = std::max(b.xmax, x);
        b.zmin = std::min(b.zmin, z), b.zmax = std::max(b.zmax, z);
      }
      break;
    }
    case ObstacleSpec::Polygon: {
      b = {1e30f, -1e30f, 1e30f, -1e30f, 1e30f, -1e30f};
      for (const glm::vec3& v : o.vertices) {
        b.xmin = std::min(b.xmin, v.x), b.xmax = std::max(b.xmax, v.x);
        b.ymin = std::min(b.ymin, v.y), b.ymax = std::max(b.ymax, v.y);
        b.zmin = std::min(b.zmin, v.z), b.zmax = std::max(b.zmax, v.z);
      }
      break;
    }
    default:
      b = o.bounds;
  }
  return b;
}

}  // namespace

float obstaclePenetration(const Obstacle& o, glm::vec2 p, float r) {
  switch (o.kind) {
    case ObstacleSpec::Circle: {
      const float d = glm::length(p - glm::vec2(o.position.x, o.position.z));
      return std::max(0.0f, o.radius + r - d);
    }
    case ObstacleSpec::OrientedBox:
    case ObstacleSpec::OrientedWall: {
      const glm::vec2 l = toLocal(o, p);
      return boxPenetration(-0.5f * o.size.x, 0.5f * o.size.x, -0.5f * o.size.z, 0.5f * o.size.z, l, r);
    }
    default:  // Box; a Polygon by its bounding box
      return boxPenetration(o.bounds.xmin, o.bounds.xmax, o.bounds.zmin, o.bounds.zmax, p, r);
  }
}

bool obstacleOverlaps(const Obstacle& o, glm::vec2 p, float r) {
  switch (o.kind) {
    case ObstacleSpec::Circle:
      return circleOverlapsCircle({o.position.x, o.position.z}, o.radius, p, r);
    case ObstacleSpec::OrientedBox:
    case ObstacleSpec::OrientedWall: {
      const glm::vec2 l = toLocal(o, p);
      return boxOverlapsCircle(-0.5f * o.size.x, 0.5f * o.size.x, -0.5f * o.size.z, 0.5f * o.size.z, l, r);
    }
    default:
      return boxOverlapsCircle(o.bounds.xmin, o.bounds.xmax, o.bounds.zmin, o.bounds.zmax, p, r);
  }
}

// ---------------------------------------------------------------------------------------------
// The placement grid: a copy of the behaviour of SteerSuite's grid database where it decides
// which items a placement is tested against (cell ranges, the per-cell capacity, index rounding).

namespace {

class PlacementGrid {
 public:
  PlacementGrid(float xmin, float xmax, float zmin, float zmax, unsigned cells, unsigned capacity)
      : nx_(cells), nz_(cells), cap_(capacity) {
    // SteerSuite's constructor swaps x for an inverted z range too; kept so degenerate worlds behave alike.
    if (xmin > xmax) std::swap(xmin, xmax);
    if (zmin > zmax) std::swap(xmin, xmax);
    xo_ = xmin, zo_ = zmin;
    xs_ = xmax - xmin, zs_ = zmax - zmin;
    xi_ = 1.0f / xs_, zi_ = 1.0f / zs_;
    // A world with no extent (or SteerSuite's swap leaving it inverted) holds nothing: placements
    // are then tested against nothing instead of reading cells through undefined index arithmetic.
    valid_ = xs_ > 0 && zs_ > 0 && std::isfinite(xi_) && std::isfinite(zi_);
    items_.assign(size_t(nx_) * nz_ * cap_, -1);
  }

  void add(int item, float xmin, float xmax, float zmin, float zmax) {
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!valid_ || !clamp(xmin, xmax, zmin, zmax, a, b, c, d)) return;
    for (unsigned i = a; i <= b; ++i)
      for (unsigned j = c; j <= d; ++j) {
        int* cell = &items_[(size_t(i) * nz_ + j) * cap_];
        for (unsigned k = 0; k < cap_; ++k)
          if (cell[k] < 0) {
            cell[k] = item;
            break;
          }  // a full cell drops the item, as SteerSuite's does
      }
  }

  void query(float xmin, float xmax, float zmin, float zmax, std::set<int>& out) const {
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!valid_ || !std::isfinite(xmin) || !std::isfinite(xmax) || !std::isfinite(zmin) || !std::isfinite(zmax)) return;
    clamp(xmin, xmax, zmin, zmax, a, b, c, d);  // result ignored, as in SteerSuite
    for (unsigned i = a; i <= b; ++i)
      for (unsigned j = c; j <= d; ++j) {
        const int* cell = &items_[(size_t(i) * nz_ + j) * cap_];
        for (unsigned k = 0; k < cap_; ++k)
          if (cell[k] >= 0) out.insert(cell[k]);
      }
  }

 private:
  static float roundClose(float f) {
    const float eps = 0.00005f;
    const unsigned i = static_cast<unsigned>(f);
    const float diff = f - static_cast<float>(i);
    if ((1 - diff < eps && 1 - diff > -eps) || (diff < eps && diff > -eps)) return static_cast<float>(static_cast<unsigned>(f + 0.5));
    return f;
  }
  unsigned lowIndex(float v, float o, float inv, unsigned n) const {
    const float f = std::clamp(((v - o) * inv) * static_cast<float>(n), 0.0f, static_cast<float>(n));
    return static_cast<unsigned>(std::floor(roundClose(f)));
  }
  unsigned highIndex(float v, float o, float inv, unsigned n) const {
    const float f = std::clamp(((v - o) * inv) * static_cast<float>(n), 0.0f, static_cast<float>(n));
    const float c = std::ceil(roundClose(f));
    return c >= 1 ? std::min(static_cast<unsigned>(c) - 1, n - 1) : 0;  // SteerSuite would wrap below 0
  }
  bool clamp(float xmin, float xmax, float zmin, float zmax, unsigned& a, unsigned& b, unsigned& c, unsigned& d) const {
    if (xmin < xo_) a = 0;
    else if (xmin > xo_ + xs_) return false;
    else a = std::min(lowIndex(xmin, xo_, xi_, nx_), nx_ - 1);
    if (zmin < zo_) c = 0;
    else if (zmin > zo_ + zs_) return false;
    else c = std::min(lowIndex(zmin, zo_, zi_, nz_), nz_ - 1);
    if (xmax >= xo_ + xs_) b = nx_ - 1;
    else if (xmax < xo_) return false;
    else b = highIndex(xmax, xo_, xi_, nx_);
    if (zmax >= zo_ + zs_) d = nz_ - 1;
    else if (zmax < zo_) return false;
    else d = highIndex(zmax, zo_, zi_, nz_);
    return true;
  }

  unsigned nx_, nz_, cap_;
  bool valid_ = false;
  float xo_ = 0, zo_ = 0, xs_ = 1, zs_ = 1, xi_ = 1, zi_ = 1;
  std::vector<int> items_;
};

// What a grid item id stands for: a fixed obstacle, the shared record of an obstacleRegion, or a
// placed agent. Overlap tests use the item's current geometry (the region record's latest box).
struct Items {
  struct Item {
    enum Kind { FixedObstacle, RegionRecord, PlacedAgent } kind;
    int index;
  };
  std::vector<Item> items;
  std::vector<Bounds> regionLatest;  // per region record: the box placed most recently
  const std::vector<Obstacle>* obstacles = nullptr;
  const std::vector<Agent>* agents = nullptr;

  bool overlaps(int id, glm::vec2 p, float r) const {
    const Item& it = items[static_cast<size_t>(id)];
    switch (it.kind) {
      case Item::FixedObstacle: return obstacleOverlaps((*obstacles)[static_cast<size_t>(it.index)], p, r);
      case Item::RegionRecord: {
        const Bounds& b = regionLatest[static_cast<size_t>(it.index)];
        return boxOverlapsCircle(b.xmin, b.xmax, b.zmin, b.zmax, p, r);
      }
      case Item::PlacedAgent: {
        const Agent& a = (*agents)[static_cast<size_t>(it.index)];
        return circleOverlapsCircle({a.position.x, a.position.z}, a.radius, p, r);
      }
    }
    return false;
  }
};

glm::vec3 randomPosition(const PlacementGrid& grid, const Items& items, const Bounds& region, float radius,
                         bool excludeAgents, MTRand& rng, const std::string& where) {
  const float xspan = region.xmax - region.xmin - 2 * radius;
  const float zspan = region.zmax - region.zmin - 2 * radius;
  std::set<int> near;
  for (int tries = 1;; ++tries) {
    glm::vec3 p{0.0f};
    p.x = region.xmin + radius + static_cast<float>(rng.rand(xspan));
    p.z = region.zmin + radius + static_cast<float>(rng.rand(zspan));
    near.clear();
    grid.query(p.x - radius, p.x + radius, p.z - radius, p.z + radius, near);
    bool hit = false;
    for (int id : near) {
      if (excludeAgents && items.items[static_cast<size_t>(id)].kind == Items::Item::PlacedAgent) continue;
      if (items.overlaps(id, {p.x, p.z}, radius)) {
        hit = true;
        break;
      }
    }
    if (!hit) return p;
    if (tries >= 10000) throw Error(where + ": gave up after 10000 tries to find a free random position (region too dense)");
  }
}

Agent makeAgent(const AgentSpec& s, glm::vec3 position, MTRand& rng) {
  Agent a;
  a.name = s.kind == AgentSpec::Region ? "" : s.name;
  a.position = position;
  if (s.init.directionRandom) {
    const float angle = static_cast<float>(rng.rand(2.0 * M_PI));
    a.direction = {std::cos(angle), 0.0f, std::sin(angle)};
  } else {
    a.direction = s.init.direction;
  }
  a.radius = s.init.radius;
  a.speed = s.init.speed;
  a.goals = s.goals;
  a.line = s.line;
  return a;
}

}  // namespace

ExpandedCase expandTestCase(const TestCase& tc) {
  ExpandedCase out;
  out.source = tc;
  MTRand rng(2);
  const Bounds& w = tc.worldBounds;
  PlacementGrid grid(w.xmin, w.xmax, w.zmin, w.zmax, 200, 10);
  Items items;
  items.obstacles = &out.obstacles;
  items.agents = &out.agents;

  // 1. Fixed obstacles, file order; randomly placed non-region obstacles are dropped.
  out.obstacles.reserve(tc.obstacles.size());
  for (const ObstacleSpec& s : tc.obstacles) {
    if (s.kind == ObstacleSpec::Region || s.positionRandom) continue;
    Obstacle o;
    o.kind = s.kind;
    o.bounds = s.bounds;
    o.position = s.position;
    o.radius = s.radius;
    o.height = s.height;
    o.size = s.size;
    o.thetaY = s.thetaY;
    o.doorLocation = s.doorLocation;
    o.doorRadius = s.doorRadius;
    o.vertices = s.vertices;
    o.line = s.line;
    o.bounds = footprintBounds(o);
    out.obstacles.push_back(o);
    const int id = static_cast<int>(items.items.size());
    items.items.push_back({Items::Item::FixedObstacle, static_cast<int>(out.obstacles.size() - 1)});
    grid.add(id, o.bounds.xmin, o.bounds.xmax, o.bounds.zmin, o.bounds.zmax);
  }

  // The raw agents in file order: one per <agent>, numAgents per <agentRegion>.
  struct Raw {
    const AgentSpec* spec;
    bool random;
    Bounds region;
  };
  std::vector<Raw> raw;
  for (const AgentSpec& s : tc.agents) {
    if (s.kind == AgentSpec::Region) {
      const bool random = !s.init.hasPosition || s.init.positionRandom;
      for (int k = 0; k < s.numAgents; ++k) raw.push_back({&s, random, s.regionBounds});
    } else {
      raw.push_back({&s, s.init.positionRandom, tc.worldBounds});
    }
  }

  // 2. Agents with a fixed position (not entered into the placement grid).
  out.agents.reserve(raw.size());
  for (const Raw& r : raw)
    if (!r.random) out.agents.push_back(makeAgent(*r.spec, r.spec->init.position, rng));

  // 3. Emitters with a fixed position; a randomly placed one is dropped.
  for (const AgentSpec& s : tc.emitters) {
    if (s.init.positionRandom) continue;
    Agent a = makeAgent(s, s.init.position, rng);
    a.fromEmitter = true;
    out.emitters.push_back(a);
  }

  // 4. Region boxes, one shared record per obstacleRegion.
  for (const ObstacleSpec& s : tc.obstacles) {
    if (s.kind != ObstacleSpec::Region) continue;
    const int record = static_cast<int>(items.regionLatest.size());
    items.regionLatest.push_back({});
    const int id = static_cast<int>(items.items.size());
    items.items.push_back({Items::Item::RegionRecord, record});
    const std::string where = tc.file + ":" + std::to_string(s.line) + ": <obstacleRegion>";
    for (int k = 0; k < s.numObstacles; ++k) {
      const glm::vec3 p = randomPosition(grid, items, s.regionBounds, s.obstacleSize, false, rng, where);
      const float off = s.obstacleSize * 0.5f;
      Obstacle o;
      o.kind = ObstacleSpec::Box;
      o.bounds = {p.x - off, p.x + off, 0.0f, s.obstacleHeight, p.z - off, p.z + off};
      o.fromRegion = true;
      o.line = s.line;
      out.obstacles.push_back(o);
      items.regionLatest[static_cast<size_t>(record)] = o.bounds;
      grid.add(id, o.bounds.xmin, o.bounds.xmax, o.bounds.zmin, o.bounds.zmax);
    }
  }

  // 5. Randomly placed agents, file order; each enters the grid.
  for (const Raw& r : raw) {
    if (!r.random) continue;
    const std::string where = tc.file + ":" + std::to_string(r.spec->line) + ": <" +
                              (r.spec->kind == AgentSpec::Region ? "agentRegion" : "agent") + ">";
    const glm::vec3 p = randomPosition(grid, items, r.region, r.spec->init.radius, false, rng, where);
    Agent a = makeAgent(*r.spec, p, rng);
    a.fromRandom = true;
    out.agents.push_back(a);
    const int id = static_cast<int>(items.items.size());
    items.items.push_back({Items::Item::PlacedAgent, static_cast<int>(out.agents.size() - 1)});
    grid.add(id, p.x - a.radius, p.x + a.radius, p.z - a.radius, p.z + a.radius);
  }
  return out;
}

void resolveRandomGoals(ExpandedCase& c) {
  // SteerSim's own grid by default: 200 m x 200 m centred on the origin, 200 x 200 cells. The
  // capacity (7 items per cell) is SteerSim's default option; agents are ignored by the search.
  PlacementGrid grid(-100.0f, 100.0f, -100.0f, 100.0f, 200, 7);
  Items items;
  items.obstacles = &c.obstacles;
  items.agents = &c.agents;
  for (size_t i = 0; i < c.obstacles.size(); ++i) {
    const Bounds& b = c.obstacles[i].bounds;
    const int id = static_cast<int>(items.items.size());
    items.items.push_back({Items::Item::FixedObstacle, static_cast<int>(i)});
    grid.add(id, b.xmin, b.xmax, b.zmin, b.zmax);
  }
  MTRand rng(2);
  const Bounds everywhere{-100.0f, 100.0f, 0.0f, 0.0f, -100.0f, 100.0f};
  auto resolve = [&](Agent& a) {
    for (Goal& g : a.goals) {
      if (!g.targetIsRandom) continue;
      const std::string where = c.source.file + ":" + std::to_string(g.line) + ": random goal";
      g.targetLocation = randomPosition(grid, items, everywhere, 1.0f, true, rng, where);
      g.targetIsRandom = false;
    }
  };
  for (Agent& a : c.agents) resolve(a);
  for (Agent& a : c.emitters) resolve(a);
}

}  // namespace gp::steersuite
