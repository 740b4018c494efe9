#include "world/spatial_grid.h"

#include <algorithm>

namespace gp {

SpatialGrid::SpatialGrid(const SpatialGrid& o)
    : cell_(o.cell_), entries_(o.entries_), cells_(o.cells_), big_(o.big_), seen_(o.seen_), stamp_(o.stamp_), count_(o.count_),
      large_(o.large_) {
  rebuildDense(o.denseX0_, o.denseX0_ + static_cast<int>(o.denseW_) - 1, o.denseZ0_, o.denseZ0_ + static_cast<int>(o.denseH_) - 1);
}

SpatialGrid& SpatialGrid::operator=(const SpatialGrid& o) {
  if (this != &o) {
    SpatialGrid copy(o);
    cell_ = copy.cell_;
    entries_ = std::move(copy.entries_);
    cells_ = std::move(copy.cells_);
    big_ = std::move(copy.big_);
    seen_ = std::move(copy.seen_);
    stamp_ = copy.stamp_;
    count_ = copy.count_;
    large_ = std::move(copy.large_);
    rebuildDense(copy.denseX0_, copy.denseX0_ + static_cast<int>(copy.denseW_) - 1, copy.denseZ0_,
                 copy.denseZ0_ + static_cast<int>(copy.denseH_) - 1);
  }
  return *this;
}

// Points the dense array, over cells [x0, x1] x [z0, z1] (empty when x1 < x0), at the map's cells.
void SpatialGrid::rebuildDense(int x0, int x1, int z0, int z1) {
  denseX0_ = x0;
  denseZ0_ = z0;
  denseW_ = std::max<int64_t>(0, static_cast<int64_t>(x1) - x0 + 1);
  denseH_ = std::max<int64_t>(0, static_cast<int64_t>(z1) - z0 + 1);
  if (denseW_ == 0 || denseH_ == 0) denseW_ = denseH_ = 0;
  dense_.assign(static_cast<size_t>(denseW_ * denseH_), nullptr);
  outside_ = 0;
  for (auto& [k, ids] : cells_) {
    const int x = static_cast<int>(k >> 32);
    const int z = static_cast<int>(static_cast<uint32_t>(k));  // key() keeps z's bits in the low word
    const int64_t dx = static_cast<int64_t>(x) - denseX0_, dz = static_cast<int64_t>(z) - denseZ0_;
    if (dx >= 0 && dx < denseW_ && dz >= 0 && dz < denseH_) dense_[static_cast<size_t>(dx * denseH_ + dz)] = &ids;
    else ++outside_;
  }
}

std::vector<uint32_t>& SpatialGrid::cellForInsert(int x, int z) {
  auto [it, added] = cells_.try_emplace(key(x, z));
  if (!added) return it->second;
  const int64_t dx = static_cast<int64_t>(x) - denseX0_, dz = static_cast<int64_t>(z) - denseZ0_;
  if (dx >= 0 && dx < denseW_ && dz >= 0 && dz < denseH_) {
    dense_[static_cast<size_t>(dx * denseH_ + dz)] = &it->second;
    return it->second;
  }
  // Outside the rectangle: grow it to hold the cell, with as much room again to spare (so objects
  // filed one by one, or a walker entering new cells, rebuild it only now and then), unless that
  // passes the size cap; a cell left outside is found through the map.
  const bool empty = denseW_ == 0;
  int64_t x0 = empty ? x : std::min<int64_t>(denseX0_, x), x1 = empty ? x : std::max<int64_t>(denseX0_ + denseW_ - 1, x);
  int64_t z0 = empty ? z : std::min<int64_t>(denseZ0_, z), z1 = empty ? z : std::max<int64_t>(denseZ0_ + denseH_ - 1, z);
  if ((x1 - x0 + 1) * (z1 - z0 + 1) > kMaxDenseCells) {
    ++outside_;
    return it->second;
  }
  // Near the cap, less room (halved until it fits) rather than none: with none, every walker
  // stepping past the edge rebuilt the whole rectangle (2.7 MB at 1,000 actors on the streets).
  int64_t mx = (x1 - x0) / 2 + 4, mz = (z1 - z0) / 2 + 4;
  while ((mx > 0 || mz > 0) && (x1 - x0 + 1 + 2 * mx) * (z1 - z0 + 1 + 2 * mz) > kMaxDenseCells) {
    mx /= 2;
    mz /= 2;
  }
  x0 -= mx;
  x1 += mx;
  z0 -= mz;
  z1 += mz;
  constexpr int64_t lo = INT32_MIN, hi = INT32_MAX;
  rebuildDense(static_cast<int>(std::clamp(x0, lo, hi)), static_cast<int>(std::clamp(x1, lo, hi)),
               static_cast<int>(std::clamp(z0, lo, hi)), static_cast<int>(std::clamp(z1, lo, hi)));
  return it->second;
}

void SpatialGrid::eraseCell(int x, int z) {
  cells_.erase(key(x, z));
  const int64_t dx = static_cast<int64_t>(x) - denseX0_, dz = static_cast<int64_t>(z) - denseZ0_;
  if (dx >= 0 && dx < denseW_ && dz >= 0 && dz < denseH_) dense_[static_cast<size_t>(dx * denseH_ + dz)] = nullptr;
  else --outside_;
}

void SpatialGrid::unfile(uint32_t id) {
  Entry& e = entries_[id];
  if (e.big) {
    big_.erase(std::remove(big_.begin(), big_.end(), id), big_.end());
    e.big = false;
    return;
  }
  for (int x = e.x0; x <= e.x1; ++x)
    for (int z = e.z0; z <= e.z1; ++z) {
      auto it = cells_.find(key(x, z));
      if (it == cells_.end()) continue;
      auto& v = it->second;
      v.erase(std::remove(v.begin(), v.end(), id), v.end());
      if (v.empty()) eraseCell(x, z);
    }
  e.x1 = e.x0 - 1;
}

void SpatialGrid::setLarge(uint32_t id, bool large) {
  Entry& e = entries_[id];
  if (e.large == large) return;
  e.large = large;
  if (large) large_.push_back(id);
  else large_.erase(std::remove(large_.begin(), large_.end(), id), large_.end());
}

void SpatialGrid::update(uint32_t id, glm::vec2 c, float radius) {
  if (id >= entries_.size()) {
    entries_.resize(id + 1);
    seen_.resize(id + 1, 0u);
  }
  setLarge(id, radius > cell_);
  Entry& e = entries_[id];
  const int x0 = cellOf(c.x - radius), x1 = cellOf(c.x + radius), z0 = cellOf(c.y - radius), z1 = cellOf(c.y + radius);
  e.centre = c;
  e.radius = radius;
  if (e.present && !e.big && x0 == e.x0 && x1 == e.x1 && z0 == e.z0 && z1 == e.z1) return;  // same cells
  if (e.present) unfile(id);
  else ++count_;
  e.present = true;
  e.x0 = x0;
  e.x1 = x1;
  e.z0 = z0;
  e.z1 = z1;
  if (static_cast<int64_t>(x1 - x0 + 1) * (z1 - z0 + 1) > kMaxCellsPerObject) {
    e.big = true;
    big_.push_back(id);
    return;
  }
  for (int x = x0; x <= x1; ++x)
    for (int z = z0; z <= z1; ++z) cellForInsert(x, z).push_back(id);
}

void SpatialGrid::remove(uint32_t id) {
  if (id >= entries_.size() || !entries_[id].present) return;
  setLarge(id, false);
  unfile(id);
  entries_[id].present = false;
  --count_;
}

void SpatialGrid::clear() {
  cells_.clear();
  dense_.clear();
  denseX0_ = denseZ0_ = 0;
  denseW_ = denseH_ = 0;
  outside_ = 0;
  big_.clear();
  entries_.clear();
  seen_.clear();
  count_ = 0;
  large_.clear();
}

}  // namespace gp
