// CacheArena: spans never overlap and keep what was written however others come and go, freed
// spans are merged and reused, and free memory goes back to the system (pages no longer resident,
// empty mappings unmapped) once more than the kept amount lies free.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "agents/cache_arena.h"
#include "agents/random.h"

namespace gp {
namespace {

struct Span {
  uint8_t* p;
  size_t n;
  uint8_t fill;
};

bool intact(const Span& s) {
  for (size_t i = 0; i < s.n; ++i)
    if (s.p[i] != static_cast<uint8_t>(s.fill + i)) return false;
  return true;
}

TEST(CacheArena, SpansKeepTheirBytesAndNeverOverlapUnderChurn) {
  CacheArena arena(size_t{4} << 20);  // small regions, so that several are made and emptied
  std::map<uintptr_t, Span> live;
  size_t expectLive = 0;
  for (uint64_t step = 0; step < 4000; ++step) {
    const uint64_t h = mix64(step * 0x9e3779b97f4a7c15ULL + 11);
    const bool take = live.empty() || h % 5 < 3;
    if (take) {
      // Mostly frame-sized spans, a few larger than a region, some tiny.
      const size_t n = h % 97 == 0 ? (size_t{5} << 20) + h % 1000 : 1 + (h >> 8) % 300000;
      Span s{arena.allocate(n), n, static_cast<uint8_t>(h >> 40)};
      ASSERT_NE(s.p, nullptr);
      ASSERT_EQ(reinterpret_cast<uintptr_t>(s.p) % 16, 0u);
      for (size_t i = 0; i < n; ++i) s.p[i] = static_cast<uint8_t>(s.fill + i);
      const auto key = reinterpret_cast<uintptr_t>(s.p);
      auto after = live.lower_bound(key);
      if (after != live.end()) {
        ASSERT_LE(key + CacheArena::rounded(n), after->first) << "overlaps the next span";
      }
      if (after != live.begin()) {
        const Span& before = std::prev(after)->second;
        ASSERT_LE(reinterpret_cast<uintptr_t>(before.p) + CacheArena::rounded(before.n), key) << "overlaps the previous span";
      }
      live.emplace(key, s);
      expectLive += CacheArena::rounded(n);
    } else {
      auto it = live.begin();
      std::advance(it, static_cast<long>((h >> 16) % live.size()));
      ASSERT_TRUE(intact(it->second)) << "a span's bytes changed at step " << step;
      arena.release(it->second.p, it->second.n);
      expectLive -= CacheArena::rounded(it->second.n);
      live.erase(it);
    }
    ASSERT_EQ(arena.liveBytes(), expectLive);
  }
  for (auto& [key, s] : live) {
    EXPECT_TRUE(intact(s));
    arena.release(s.p, s.n);
  }
  EXPECT_EQ(arena.liveBytes(), 0u);
  arena.trim();
  EXPECT_EQ(arena.regions(), 0u) << "empty mappings are unmapped";
  EXPECT_EQ(arena.mappedBytes(), 0u);
}

TEST(CacheArena, FreedNeighboursMergeAndAreReused) {
  CacheArena arena;
  uint8_t* a = arena.allocate(1000);
  uint8_t* b = arena.allocate(2000);
  uint8_t* c = arena.allocate(3000);
  uint8_t* guard = arena.allocate(16);
  ASSERT_EQ(b, a + CacheArena::rounded(1000));
  ASSERT_EQ(c, b + CacheArena::rounded(2000));
  arena.release(a, 1000);
  arena.release(c, 3000);
  arena.release(b, 2000);  // joins both neighbours into one span
  uint8_t* abc = arena.allocate(CacheArena::rounded(1000) + CacheArena::rounded(2000) + CacheArena::rounded(3000));
  EXPECT_EQ(abc, a) << "the three freed spans were not merged";
  // Best fit: a freed span of the right size is used before the region's untouched rest.
  uint8_t* d = arena.allocate(5000);
  uint8_t* e = arena.allocate(16);
  arena.release(d, 5000);
  EXPECT_EQ(arena.allocate(4990), d);
  (void)guard;
  (void)e;
  EXPECT_EQ(arena.regions(), 1u);
}

#if defined(__linux__)
size_t residentPages(const uint8_t* p, size_t n) {
  const size_t ps = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  const auto lo = reinterpret_cast<uintptr_t>(p) / ps * ps;
  const auto hi = (reinterpret_cast<uintptr_t>(p) + n + ps - 1) / ps * ps;
  std::vector<unsigned char> v((hi - lo) / ps);
  if (mincore(reinterpret_cast<void*>(lo), hi - lo, v.data()) != 0) return SIZE_MAX;
  size_t r = 0;
  for (unsigned char x : v) r += x & 1;
  return r;
}

TEST(CacheArena, FreeMemoryBeyondTheKeptAmountGoesBackToTheSystem) {
  CacheArena arena(size_t{8} << 20);
  arena.setKeep(size_t{3} << 20);
  const size_t n = size_t{1} << 20;
  std::vector<uint8_t*> spans;
  for (int i = 0; i < 6; ++i) {
    spans.push_back(arena.allocate(n));
    std::memset(spans.back(), 0xab, n);
  }
  uint8_t* first = spans[0];
  ASSERT_EQ(residentPages(first, n), (n + 4095) / 4096);
  arena.release(spans[0], n);
  arena.release(spans[1], n);  // 2 MB free: under the kept 3 MB, still resident for reuse
  EXPECT_GT(residentPages(first, n), 0u);
  arena.release(spans[2], n);
  arena.release(spans[3], n);  // 4 MB free: beyond the kept amount, every free page handed back
  EXPECT_EQ(residentPages(first, 4 * n), 0u);
  EXPECT_GT(residentPages(spans[4], n), 0u) << "live spans stay";
  EXPECT_EQ(spans[4][n - 1], 0xab);
  // Reused after being handed back (3.5 MB fits only the merged 4 MB, not the 2 MB left at the
  // region's end): the span reads as zero bytes, is writable, and the region is the same one.
  uint8_t* again = arena.allocate(3 * n + n / 2);
  EXPECT_EQ(again, first);
  EXPECT_EQ(again[0], 0);
  EXPECT_EQ(again[3 * n], 0);
  again[0] = 7;
  EXPECT_EQ(again[0], 7);
  EXPECT_EQ(arena.regions(), 1u);
}
#endif

}  // namespace
}  // namespace gp
