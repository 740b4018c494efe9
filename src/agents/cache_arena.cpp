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

constexpr size_t kHuge = size_t{2} << 20;  // a transparent huge page on x86-64 and arm64 (4 KB base)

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

CacheArena::CacheArena(size_t regionBytes) : regionBytes_(roundUp(regionBytes < kHuge ? kHuge : regionBytes, kHuge)) {}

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
  r->size = atLeast > regionBytes_ ? roundUp(atLeast, kHuge) : regionBytes_;
#if defined(__linux__)
  // Map one huge page more than needed and trim to a 2 MB boundary, so that every 2 MB of the
  // region can be a huge page.
  const size_t span = r->size + kHuge;
  void* m = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (m == MAP_FAILED) throw std::bad_alloc();
  auto* raw = static_cast<uint8_t*>(m);
  auto* base = reinterpret_cast<uint8_t*>(roundUp(reinterpret_cast<uintptr_t>(raw), kHuge));
  if (base > raw) munmap(raw, static_cast<size_t>(base - raw));
  if (raw + span > base + r->size) munmap(base + r->size, static_cast<size_t>(raw + span - (base + r->size)));
#if defined(MADV_HUGEPAGE)
  madvise(base, r->size, MADV_HUGEPAGE);  // advice only: without huge pages it works as before
#endif
  r->base = base;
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
