#pragma once
// SpatialGrid: a uniform grid over the ground plane (x, z) answering "objects within r of p" and
// "objects in this cone" without scanning every object. Each object is stored in every cell its
// footprint circle overlaps; moving objects are re-filed when they change cell.
// The cells live in a hash map (which fixes the order queries report objects in); a dense array
// over the occupied rectangle points at them, so a query's cells are found by indexing instead of
// hashing (a 15 m query looks at 256 cells). Far-flung cells beyond the array's size cap are found
// in the map.
// Queries report in an order that follows the grid's filing history, not the frame's state (a
// restore files objects anew): a caller whose result depends on the order sorts what it is given.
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
  SpatialGrid(const SpatialGrid& o);
  SpatialGrid& operator=(const SpatialGrid& o);

  // Inserts or moves object `id` (a dense index) with a footprint circle (centre x,z; radius m).
  void update(uint32_t id, glm::vec2 centre, float radius);
  void remove(uint32_t id);
  void clear();

  // Calls fn(id) once for every object whose footprint circle comes within `r` of `p`.
  template <class Fn>
  void within(glm::vec2 p, float r, Fn&& fn) const {
    visitDisc(p, r, [](int, int, const CellBox&) { return true; }, fn);
  }
  // Objects within `r` of `p` whose footprint lies (at least partly) within `halfAngleDeg` of
  // the horizontal direction `dir` (unit, x,z).
  template <class Fn>
  void inCone(glm::vec2 p, glm::vec2 dir, float halfAngleDeg, float r, Fn&& fn) const {
    const Cone cone(p, dir, halfAngleDeg);
    // A cone no wider than a half plane: a cell wholly behind the apex need not be looked in. An
    // object reported reaches into the half plane ahead, so it is filed in a cell there - or, when
    // that cell lies beyond the query's box, in the box's last column or row towards `dir` (the
    // cell it gives when moved into the box), which is always looked in.
    const float behind = -(0.70711f * cell_ + kStripSlack);
    const bool cull = halfAngleDeg <= 90.0f;
    visitDisc(
        p, r,
        [&](int x, int z, const CellBox& box) {
          if (!cull || x == (dir.x >= 0 ? box.x1 : box.x0) || z == (dir.y >= 0 ? box.z1 : box.z0)) return true;
          const glm::vec2 cc((static_cast<float>(x) + 0.5f) * cell_, (static_cast<float>(z) + 0.5f) * cell_);
          return glm::dot(cc - p, dir) >= behind;
        },
        [&](uint32_t id) {
          if (cone.accepts(entries_[id])) fn(id);
        });
  }
  // What inCone(p, dir, halfAngleDeg, r) reports, restricted to objects whose footprint centre lies
  // within the strip ahead of p: 0..`length` m along `dir` (unit), at most `halfWidth` m to either
  // side, each bound widened by twice the object's footprint radius and 1 cm (so a footprint of
  // that radius about any point within its radius of the centre still touches the strip, and a
  // point-sized object's minimum width counts). Only the cells near
  // the strip are visited: a corridor query along a 12 m path looks at a fraction of the cells of
  // the half disc around it. As for every query, the order follows the grid's filing history, not
  // the frame's state (a restore files objects anew): a caller whose result depends on it sorts.
  template <class Fn>
  void inStrip(glm::vec2 p, glm::vec2 dir, float length, float halfWidth, float halfAngleDeg, float r, Fn&& fn) const {
    const Cone cone(p, dir, halfAngleDeg);
    const glm::vec2 left(-dir.y, dir.x);
    auto test = [&](uint32_t id) {
      const Entry& e = entries_[id];
      const glm::vec2 d = e.centre - p;
      const float reach = r + e.radius, widen = 2.0f * e.radius + kStripSlack;
      if (glm::dot(d, d) > reach * reach) return;
      const float a = glm::dot(d, dir), b = glm::dot(d, left);
      if (a < -widen || a > length + widen || std::fabs(b) > halfWidth + widen) return;
      if (cone.accepts(e)) fn(id);
    };
    if (++stamp_ == 0) {
      std::fill(seen_.begin(), seen_.end(), 0u);
      stamp_ = 1;
    }
    auto once = [&](uint32_t id) {
      if (seen_[id] == stamp_) return;
      seen_[id] = stamp_;
      test(id);
    };
    for (uint32_t id : big_) once(id);
    for (uint32_t id : large_) once(id);
    // The others' radii are at most a cell: the strip widened by two cells holds every centre
    // reported (none lies beyond r + its radius along it), and each is filed in its centre's cell.
    const float w = 2.0f * cell_ + kStripSlack;
    const float a0 = -w, a1 = std::min(length, r) + w, b1 = halfWidth + w;
    const glm::vec2 mid = p + dir * (0.5f * (a0 + a1));
    const float ha = 0.5f * (a1 - a0);
    const float ex = ha * std::fabs(dir.x) + b1 * std::fabs(left.x), ez = ha * std::fabs(dir.y) + b1 * std::fabs(left.y);
    const int x0 = cellOf(mid.x - ex), x1 = cellOf(mid.x + ex), z0 = cellOf(mid.y - ez), z1 = cellOf(mid.y + ez);
    if (static_cast<int64_t>(x1 - x0 + 1) * (z1 - z0 + 1) > static_cast<int64_t>(cells_.size()) * 4) {
      for (const auto& [k, ids] : cells_)
        for (uint32_t id : ids) once(id);
      return;
    }
    // A cell is visited when its square meets the widened strip on the strip's own axes (the box's
    // bounds already cover the x and z axes).
    const float h = 0.5f * cell_, cellReachA = h * (std::fabs(dir.x) + std::fabs(dir.y)),
                cellReachB = h * (std::fabs(left.x) + std::fabs(left.y));
    for (int x = x0; x <= x1; ++x)
      for (int z = z0; z <= z1; ++z) {
        const glm::vec2 cc((static_cast<float>(x) + 0.5f) * cell_, (static_cast<float>(z) + 0.5f) * cell_);
        const glm::vec2 d = cc - mid;
        if (std::fabs(glm::dot(d, dir)) > ha + cellReachA || std::fabs(glm::dot(d, left)) > b1 + cellReachB) continue;
        if (const std::vector<uint32_t>* ids = cellAt(x, z))
          for (uint32_t id : *ids) once(id);
      }
  }
  size_t size() const { return count_; }

 private:
  struct Entry {
    glm::vec2 centre{0};
    float radius = 0;
    int x0 = 0, x1 = -1, z0 = 0, z1 = -1;  // cells occupied; empty range when absent
    bool present = false;
    bool big = false;  // too large to file in cells: tested by every query
    bool large = false;  // radius over a cell: listed in large_
  };
  // The angle test of inCone: the footprint circle reaches within the half angle of the direction.
  struct Cone {
    Cone(glm::vec2 p_, glm::vec2 dir_, float halfAngleDeg)
        : p(p_), dir(dir_), half(glm::radians(std::min(halfAngleDeg, 180.0f))), limit(std::acos(std::cos(half))),
          // A direction this close to the axis is inside whatever the footprint's width (the angle
          // test below, without its trigonometry): 1e-3 rad is far beyond acos's float rounding.
          cosSure(half > 2e-3f ? std::cos(half - 1e-3f) : 2.0f) {}
    bool accepts(const Entry& e) const {
      const glm::vec2 d = e.centre - p;
      const float dist = glm::length(d);
      if (dist <= e.radius) return true;  // the apex is inside the footprint
      const float c = glm::dot(d, dir) / dist;
      if (c >= cosSure) return true;
      const float widen = std::asin(std::min(1.0f, e.radius / dist));  // the footprint's angular radius
      return std::acos(std::clamp(c, -1.0f, 1.0f)) - widen <= limit;
    }
    glm::vec2 p, dir;
    float half, limit, cosSure;
  };
  static constexpr int64_t kMaxCellsPerObject = 1024;
  // Calls fn(id) once for every object whose footprint circle comes within r of p, looking only in
  // the cells of the query's box (x0..x1, z0..z1) that keepCell(x, z, box) keeps.
  struct CellBox {
    int x0, x1, z0, z1;
  };
  template <class Keep, class Fn>
  void visitDisc(glm::vec2 p, float r, Keep&& keepCell, Fn&& fn) const {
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
    const CellBox box{x0, x1, z0, z1};
    for (int x = x0; x <= x1; ++x)
      for (int z = z0; z <= z1; ++z) {
        if (!keepCell(x, z, box)) continue;
        if (const std::vector<uint32_t>* ids = cellAt(x, z))
          for (uint32_t id : *ids) test(id);
      }
  }
  static constexpr float kStripSlack = 0.01f;  // m
  int cellOf(float v) const { return static_cast<int>(std::floor(v / cell_)); }
  static int64_t key(int x, int z) { return (static_cast<int64_t>(x) << 32) ^ static_cast<uint32_t>(z); }
  void unfile(uint32_t id);
  void setLarge(uint32_t id, bool large);
  std::vector<uint32_t>& cellForInsert(int x, int z);
  void eraseCell(int x, int z);
  void rebuildDense(int x0, int x1, int z0, int z1);
  const std::vector<uint32_t>* cellAt(int x, int z) const {
    const int64_t dx = static_cast<int64_t>(x) - denseX0_, dz = static_cast<int64_t>(z) - denseZ0_;
    if (dx >= 0 && dx < denseW_ && dz >= 0 && dz < denseH_) return dense_[static_cast<size_t>(dx * denseH_ + dz)];
    if (!outside_) return nullptr;
    auto it = cells_.find(key(x, z));
    return it == cells_.end() ? nullptr : &it->second;
  }

  float cell_;
  std::vector<Entry> entries_;
  std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
  // Dense index: dense_[(x - denseX0_) * denseH_ + (z - denseZ0_)] points at cells_'s vector for
  // that cell or is null (map nodes never move, so the pointers stay valid until erased).
  static constexpr int64_t kMaxDenseCells = int64_t(1) << 20;
  std::vector<std::vector<uint32_t>*> dense_;
  int denseX0_ = 0, denseZ0_ = 0;
  int64_t denseW_ = 0, denseH_ = 0;
  size_t outside_ = 0;  // cells that exist outside the dense rectangle
  std::vector<uint32_t> big_;
  mutable std::vector<uint32_t> seen_;
  mutable uint32_t stamp_ = 0;
  size_t count_ = 0;
  std::vector<uint32_t> large_;  // objects of a radius over a cell (inStrip tests them all)
};

}  // namespace gp
