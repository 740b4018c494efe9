#pragma once
// SpatialGrid: a uniform grid over the ground plane (x, z) answering "objects within r of p" and
// "objects in this cone" without scanning every object. Each object is stored in every cell its
// footprint circle overlaps; moving objects are re-filed when they change cell.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <unordered_map>
#include <vector>

namespace gp {

class SpatialGrid {
 public:
  explicit SpatialGrid(float cellSize = 2.0f) : cell_(cellSize) {}  // metres, > 0

  // Inserts or moves object `id` (a dense index) with a footprint circle (centre x,z; radius m).
  void update(uint32_t id, glm::vec2 centre, float radius);
  void remove(uint32_t id);
  void clear();

  // Calls fn(id) once for every object whose footprint circle comes within `r` of `p`.
  template <class Fn>
  void within(glm::vec2 p, float r, Fn&& fn) const {
    if (++stamp_ == 0) {
      std::fill(seen_.begin(), seen_.end(), 0u);
      stamp_ = 1;
    }
    auto test = [&](uint32_t id) {
      if (seen_[id] == stamp_) return;
      seen_[id] = stamp_;
      const Entry& e = entries_[id];
      const float reach = r + e.radius;
      if (glm::dot(e.centre - p, e.centre - p) <= reach * reach) fn(id);
    };
    for (uint32_t id : big_) test(id);
    const int x0 = cellOf(p.x - r), x1 = cellOf(p.x + r), z0 = cellOf(p.y - r), z1 = cellOf(p.y + r);
    if (static_cast<int64_t>(x1 - x0 + 1) * (z1 - z0 + 1) > static_cast<int64_t>(cells_.size()) * 4) {
      // A query larger than the occupied area: walk the occupied cells instead.
      for (const auto& [k, ids] : cells_)
        for (uint32_t id : ids) test(id);
      return;
    }
    for (int x = x0; x <= x1; ++x)
      for (int z = z0; z <= z1; ++z) {
        auto it = cells_.find(key(x, z));
        if (it == cells_.end()) continue;
        for (uint32_t id : it->second) test(id);
      }
  }
  // Objects within `r` of `p` whose footprint lies (at least partly) within `halfAngleDeg` of
  // the horizontal direction `dir` (unit, x,z).
  template <class Fn>
  void inCone(glm::vec2 p, glm::vec2 dir, float halfAngleDeg, float r, Fn&& fn) const {
    const float cosHalf = std::cos(glm::radians(std::min(halfAngleDeg, 180.0f)));
    within(p, r, [&](uint32_t id) {
      const Entry& e = entries_[id];
      const glm::vec2 d = e.centre - p;
      const float dist = glm::length(d);
      if (dist <= e.radius) return fn(id);  // the apex is inside the footprint
      const float c = glm::dot(d, dir) / dist;
      const float widen = std::asin(std::min(1.0f, e.radius / dist));  // the footprint's angular radius
      if (std::acos(std::clamp(c, -1.0f, 1.0f)) - widen <= std::acos(cosHalf)) fn(id);
    });
  }
  size_t size() const { return count_; }

 private:
  struct Entry {
    glm::vec2 centre{0};
    float radius = 0;
    int x0 = 0, x1 = -1, z0 = 0, z1 = -1;  // cells occupied; empty range when absent
    bool present = false;
    bool big = false;  // too large to file in cells: tested by every query
  };
  static constexpr int64_t kMaxCellsPerObject = 1024;
  int cellOf(float v) const { return static_cast<int>(std::floor(v / cell_)); }
  static int64_t key(int x, int z) { return (static_cast<int64_t>(x) << 32) ^ static_cast<uint32_t>(z); }
  void unfile(uint32_t id);

  float cell_;
  std::vector<Entry> entries_;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
  std::vector<uint32_t> big_;
  mutable std::vector<uint32_t> seen_;
  mutable uint32_t stamp_ = 0;
  size_t count_ = 0;
};

}  // namespace gp
