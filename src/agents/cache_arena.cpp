#include "agents/cache_arena.h"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <new>
#include <stdexcept>
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace gp {
namespace {

constexpr size_t kGranule = size_t{2} << 20;  // regions are multiples of this

size_t roundUp(size_t n, size_t to) { return (n + to - 1) / to * to; }

size_t pageSize() {
#if defined(__linux__)
  static const size_t p = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  return p;
#else
  return 4096;
#endif
}

// Hands the whole pages inside [lo, hi) back to the system; their contents become zero.
void discard(uint8_t* lo, uint8_t* hi) {
#if defined(__linux__)
  const size_t ps = pageSize();
  const auto a = roundUp(reinterpret_cast<uintptr_t>(lo), ps);
  const auto b = reinterpret_cast<uintptr_t>(hi) / ps * ps;
  if (b > a) madvise(reinterpret_cast<void*>(a), b - a, MADV_DONTNEED);
#else
  (void)lo;
  (void)hi;
#endif
}

}  // namespace

CacheArena::CacheArena(size_t regionBytes) : regionBytes_(roundUp(regionBytes < kGranule ? kGranule : regionBytes, kGranule)) {}

CacheArena::~CacheArena() {
  for (auto& r : regions_) {
#if defined(__linux__)
    munmap(r->base, r->size);
#else
    std::free(r->base);
#endif
  }
}

CacheArena::Region* CacheArena::newRegion(size_t atLeast) {
  auto r = std::make_unique<Region>();
  r->size = atLeast > regionBytes_ ? roundUp(atLeast, kGranule) : regionBytes_;
#if defined(__linux__)
  // Ordinary pages, not advised for transparent huge pages: on this project's current virtual
  // machines a huge-page fault at times cost 2.5-3 ms (a 1,000-actor forest frame's store went
  // from 2.0 to 4.9 us per actor in some runs), while 4 KB faults cost about 1-1.5 us each, steadily
  // (docs/performance.md, session 10). An older machine had it the other way round.
  void* m = mmap(nullptr, r->size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (m == MAP_FAILED) throw std::bad_alloc();
  r->base = static_cast<uint8_t*>(m);
#else
  r->base = static_cast<uint8_t*>(std::malloc(r->size));
  if (!r->base) throw std::bad_alloc();
#endif
  mapped_ += r->size;
  Region* p = r.get();
  byBase_[p->base] = p;
  regions_.push_back(std::move(r));
  addFree(*p, 0, p->size);
  return p;
}

void CacheArena::unmap(Region* r) {
  for (const auto& [off, len] : r->free) bySize_.erase({len, reinterpret_cast<uintptr_t>(r->base), off});
  byBase_.erase(r->base);
  mapped_ -= r->size;
#if defined(__linux__)
  munmap(r->base, r->size);
#else
  std::free(r->base);
#endif
  for (size_t i = 0; i < regions_.size(); ++i)
    if (regions_[i].get() == r) {
      regions_.erase(regions_.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
}

void CacheArena::addFree(Region& r, size_t off, size_t len) {
  r.free.emplace(off, len);
  bySize_.emplace(len, reinterpret_cast<uintptr_t>(r.base), off);
}

void CacheArena::takeFree(Region& r, std::map<size_t, size_t>::iterator it) {
  bySize_.erase({it->second, reinterpret_cast<uintptr_t>(r.base), it->first});
  r.free.erase(it);
}

CacheArena::Region* CacheArena::regionOf(const uint8_t* p) {
  auto it = byBase_.upper_bound(p);
  if (it == byBase_.begin()) return nullptr;
  Region* r = std::prev(it)->second;
  return p < r->base + r->size ? r : nullptr;
}

uint8_t* CacheArena::allocate(size_t n) {
  if (n == 0) return nullptr;
  const size_t m = rounded(n);
  auto fit = bySize_.lower_bound({m, 0, 0});
  Region* r = nullptr;
  size_t off = 0, len = 0;
  if (fit != bySize_.end()) {
    len = std::get<0>(*fit);
    off = std::get<2>(*fit);
    r = byBase_.at(reinterpret_cast<const uint8_t*>(std::get<1>(*fit)));
  } else {
    r = newRegion(m);
    len = r->size;
  }
  takeFree(*r, r->free.find(off));
  if (len > m) addFree(*r, off + m, len - m);
  r->live += m;
  live_ += m;
  freedSinceTrim_ -= std::min(freedSinceTrim_, m);
  return r->base + off;
}

void CacheArena::release(uint8_t* p, size_t n) {
  if (!p) return;
  Region* r = regionOf(p);
  if (!r) throw std::logic_error("CacheArena::release: not a span of this arena");
  const size_t m = rounded(n);
  size_t lo = static_cast<size_t>(p - r->base), hi = lo + m;
  r->live -= m;
  live_ -= m;
  auto next = r->free.lower_bound(lo);
  if (next != r->free.end() && next->first == hi) {
    hi += next->second;
    auto after = std::next(next);
    takeFree(*r, next);
    next = after;
  }
  if (next != r->free.begin()) {
    auto prev = std::prev(next);
    if (prev->first + prev->second == lo) {
      lo = prev->first;
      takeFree(*r, prev);
    }
  }
  addFree(*r, lo, hi - lo);
  freedSinceTrim_ += m;
  if (freedSinceTrim_ > keep_) trim();
}

void CacheArena::trim() {
  std::vector<Region*> empty;
  for (auto& r : regions_) {
    if (r->live == 0) {
      empty.push_back(r.get());
      continue;
    }
    for (const auto& [off, len] : r->free) discard(r->base + off, r->base + off + len);
  }
  for (Region* r : empty) unmap(r);
  freedSinceTrim_ = 0;
}

}  // namespace gp
