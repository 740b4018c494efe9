#include "world/spatial_grid.h"

#include <algorithm>

namespace gp {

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
      if (v.empty()) cells_.erase(it);
    }
  e.x1 = e.x0 - 1;
}

void SpatialGrid::update(uint32_t id, glm::vec2 c, float radius) {
  if (id >= entries_.size()) {
    entries_.resize(id + 1);
    seen_.resize(id + 1, 0u);
  }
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
    for (int z = z0; z <= z1; ++z) cells_[key(x, z)].push_back(id);
}

void SpatialGrid::remove(uint32_t id) {
  if (id >= entries_.size() || !entries_[id].present) return;
  unfile(id);
  entries_[id].present = false;
  --count_;
}

void SpatialGrid::clear() {
  cells_.clear();
  big_.clear();
  entries_.clear();
  seen_.clear();
  count_ = 0;
}

}  // namespace gp
