#include "world/steersuite/steersuite_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "comms/error.h"

namespace gp::steersuite {

namespace {

// "Nearby": SteerSuite looks at the grid cells (1 m) around the agent; an object whose footprint
// comes within this much of the disc counts as near enough to close an episode.
constexpr float kNearbyMargin = 1.0f;  // m
constexpr float kCell = 2.0f;          // m, cell of our neighbour search
constexpr float kMaxCoordinate = 1e6f; // m, as the scene files' limit; keeps cell indices in range

int64_t cellKey(int cx, int cz) { return (static_cast<int64_t>(cx) << 32) ^ static_cast<uint32_t>(cz); }
int cellOf(float v) { return static_cast<int>(std::floor(v / kCell)); }

struct Cells {
  std::unordered_map<int64_t, std::vector<int>> map;
  void add(int id, float xmin, float xmax, float zmin, float zmax) {
    for (int cx = cellOf(xmin); cx <= cellOf(xmax); ++cx)
      for (int cz = cellOf(zmin); cz <= cellOf(zmax); ++cz) map[cellKey(cx, cz)].push_back(id);
  }
  template <class F>
  void visit(float xmin, float xmax, float zmin, float zmax, F&& f) const {
    for (int cx = cellOf(xmin); cx <= cellOf(xmax); ++cx)
      for (int cz = cellOf(zmin); cz <= cellOf(zmax); ++cz) {
        auto it = map.find(cellKey(cx, cz));
        if (it != map.end())
          for (int id : it->second) f(id);
      }
  }
};

}  // namespace

Metrics computeMetrics(const Trajectories& t, const std::vector<Obstacle>& obstacles) {
  const size_t n = t.radii.size();
  if (!(t.dt > 0) || !std::isfinite(t.dt)) throw Error("SteerSuite metrics: dt must be > 0, got " + std::to_string(t.dt));
  if (t.enabled.size() != t.frames.size())
    throw Error("SteerSuite metrics: " + std::to_string(t.frames.size()) + " frames of positions but " +
                std::to_string(t.enabled.size()) + " of enabled flags");
  for (size_t k = 0; k < t.frames.size(); ++k) {
    if (t.frames[k].size() != n || t.enabled[k].size() != n)
      throw Error("SteerSuite metrics: frame " + std::to_string(k) + " has " + std::to_string(t.frames[k].size()) +
                  " positions and " + std::to_string(t.enabled[k].size()) + " flags for " + std::to_string(n) + " agents");
    for (size_t i = 0; i < n; ++i)
      if (!(std::abs(t.frames[k][i].x) <= kMaxCoordinate) || !(std::abs(t.frames[k][i].y) <= kMaxCoordinate))
        throw Error("SteerSuite metrics: frame " + std::to_string(k) + ", agent " + std::to_string(i) +
                    ": position is not finite or beyond 1e6 m");
  }

  Metrics m;
  m.agents.resize(n);
  float maxRadius = 0;
  for (float r : t.radii) maxRadius = std::max(maxRadius, r);

  Cells obstacleCells;
  for (size_t j = 0; j < obstacles.size(); ++j) {
    const Bounds& b = obstacles[j].bounds;
    for (float v : {b.xmin, b.xmax, b.zmin, b.zmax})
      if (!(std::abs(v) <= kMaxCoordinate))
        throw Error("SteerSuite metrics: obstacle " + std::to_string(j) + " is not finite or beyond 1e6 m");
    obstacleCells.add(static_cast<int>(j), b.xmin, b.xmax, b.zmin, b.zmax);
  }
  // Open episodes: agent i with other agent j (key i*n+j) or with obstacle j (separate set).
  std::unordered_set<uint64_t> openAgent, openObstacle;

  for (size_t k = 1; k < t.frames.size(); ++k) {
    const auto& pos = t.frames[k];
    const auto& en = t.enabled[k];
    Cells agentCells;
    for (size_t i = 0; i < n; ++i)
      if (en[i]) agentCells.add(static_cast<int>(i), pos[i].x, pos[i].x, pos[i].y, pos[i].y);

    for (size_t i = 0; i < n; ++i) {
      if (!en[i]) continue;
      AgentMetrics& a = m.agents[i];
      a.time += t.dt;
      const glm::vec2 v = (pos[i] - t.frames[k - 1][i]) / static_cast<float>(t.dt);
      a.energy += 0.5 * (static_cast<double>(v.x) * v.x + static_cast<double>(v.y) * v.y);

      const float r = t.radii[i];
      const float reach = r + maxRadius + kNearbyMargin;
      agentCells.visit(pos[i].x - reach, pos[i].x + reach, pos[i].y - reach, pos[i].y + reach, [&](int jj) {
        const size_t j = static_cast<size_t>(jj);
        if (j == i) return;
        const float d = glm::length(pos[j] - pos[i]);
        const float gap = d - (r + t.radii[j]);
        if (gap >= kNearbyMargin) return;  // not nearby: an open episode stays open
        const float pen = -gap;
        const uint64_t key = static_cast<uint64_t>(i) * n + j;
        if (pen > kPenetrationThreshold) {
          if (openAgent.insert(key).second) ++a.collisions;
        } else {
          openAgent.erase(key);
        }
      });
      const float oreach = r + kNearbyMargin;
      std::unordered_set<int> seen;
      obstacleCells.visit(pos[i].x - oreach, pos[i].x + oreach, pos[i].y - oreach, pos[i].y + oreach, [&](int jj) {
        if (!seen.insert(jj).second) return;
        const Obstacle& o = obstacles[static_cast<size_t>(jj)];
        const uint64_t key = static_cast<uint64_t>(i) * obstacles.size() + static_cast<uint64_t>(jj);
        const float pen = obstaclePenetration(o, pos[i], r);
        if (pen > kPenetrationThreshold) {
          if (openObstacle.insert(key).second) ++a.collisions;
        } else if (obstaclePenetration(o, pos[i], r + kNearbyMargin) > 0) {
          openObstacle.erase(key);  // nearby and clear: the episode is over
        }
      });
    }
  }

  if (n > 0) {
    for (const AgentMetrics& a : m.agents) {
      m.meanCollisions += a.collisions;
      m.meanTime += a.time;
      m.meanEnergy += a.energy;
    }
    m.meanCollisions /= static_cast<double>(n);
    m.meanTime /= static_cast<double>(n);
    m.meanEnergy /= static_cast<double>(n);
    m.composite01 = 50.0 * m.meanCollisions + m.meanTime + m.meanEnergy;
  }
  return m;
}

}  // namespace gp::steersuite
