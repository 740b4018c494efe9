// FrameCache's delta coding: every frame reads back bit for bit whatever its relation to its base,
// similar frames take a fraction of their size, and evicting or dropping never leaves a frame that
// cannot be decoded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "agents/frame_cache.h"

namespace gp {
namespace {

// A blob of three segments: a slowly changing "pose" of floats, a list whose length varies, and a
// block of parameters that never changes.
struct Frame {
  std::vector<uint8_t> blob;
  std::vector<uint32_t> ends;
};

Frame makeFrame(int f, std::mt19937& rng) {
  Frame fr;
  auto put = [&](const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    fr.blob.insert(fr.blob.end(), b, b + n);
  };
  for (int j = 0; j < 64; ++j) {
    const float v = std::sin(0.05f * static_cast<float>(f) + static_cast<float>(j));
    put(&v, sizeof v);
  }
  fr.ends.push_back(static_cast<uint32_t>(fr.blob.size()));
  const int listLength = 3 + (f / 5) % 4;  // grows and shrinks every few frames
  for (int j = 0; j < listLength; ++j) {
    const int32_t id = j * 7;
    put(&id, sizeof id);
  }
  fr.ends.push_back(static_cast<uint32_t>(fr.blob.size()));
  std::uniform_int_distribution<int> byte(0, 255);
  std::mt19937 fixed(42);  // the same bytes every frame
  for (int j = 0; j < 400; ++j) fr.blob.push_back(static_cast<uint8_t>(byte(fixed)));
  if (f % 3 == 0) fr.blob[fr.blob.size() - 1 - static_cast<size_t>(rng() % 400)] ^= 0x5a;  // a rare change
  fr.ends.push_back(static_cast<uint32_t>(fr.blob.size()));
  return fr;
}

TEST(FrameCacheDelta, EveryFrameReadsBackExactlyAndSimilarFramesTakeLess) {
  std::mt19937 rng(7);
  FrameCache cache(0, 16);
  cache.resize(100);
  std::vector<std::vector<uint8_t>> want(100);
  for (int f = 0; f < 100; ++f) {
    Frame fr = makeFrame(f, rng);
    want[f] = fr.blob;
    cache.store(f, std::move(fr.blob), f, fr.ends);
  }
  std::vector<uint8_t> scratch;
  for (int f = 0; f < 100; ++f) {
    const auto v = cache.view(f, scratch);
    ASSERT_EQ(std::vector<uint8_t>(v.begin(), v.end()), want[f]) << "frame " << f;
    EXPECT_EQ(cache.get(f), want[f]);
  }
  // 7 checkpoints whole, 93 deltas; the deltas keep little more than the changed floats.
  EXPECT_EQ(cache.deltaFrames(), 93u);
  EXPECT_EQ(cache.rawBytes(), [&] { size_t n = 0; for (auto& w : want) n += w.size(); return n; }());
  EXPECT_LT(static_cast<double>(cache.bytes()), 0.55 * static_cast<double>(cache.rawBytes()));
}

TEST(FrameCacheDelta, UnsegmentedBlobsAndChangedSizesStillRoundTrip) {
  FrameCache cache(0, 4);
  cache.resize(12);
  std::vector<std::vector<uint8_t>> want(12);
  for (int f = 0; f < 12; ++f) {
    std::vector<uint8_t> b(static_cast<size_t>(50 + f * 3), static_cast<uint8_t>(f & 1));
    b[0] = static_cast<uint8_t>(f);
    want[f] = b;
    cache.store(f, std::move(b), f);  // one segment whose length changes every frame
  }
  for (int f = 0; f < 12; ++f) EXPECT_EQ(cache.get(f), want[f]) << "frame " << f;
}

TEST(FrameCacheDelta, DroppingABaseDropsTheFramesCodedAgainstIt) {
  std::mt19937 rng(3);
  FrameCache cache(0, 8);
  cache.resize(40);
  for (int f = 0; f < 40; ++f) {
    Frame fr = makeFrame(f, rng);
    cache.store(f, std::move(fr.blob), f, fr.ends);
  }
  // Re-storing frame 16 (a base) must not leave 17..23 decoding against different bytes.
  std::mt19937 other(99);
  Frame fr = makeFrame(16, other);
  fr.blob[0] ^= 0xff;
  cache.store(16, std::move(fr.blob), 16, fr.ends);
  for (int f = 17; f < 24; ++f) EXPECT_FALSE(cache.has(f)) << "frame " << f;
  EXPECT_TRUE(cache.has(15));
  EXPECT_TRUE(cache.has(24));
  cache.dropFrom(0);
  EXPECT_EQ(cache.bytes(), 0u);
  EXPECT_EQ(cache.rawBytes(), 0u);
  EXPECT_EQ(cache.deltaFrames(), 0u);
}

TEST(FrameCacheDelta, UnderABudgetEveryFrameLeftDecodes) {
  std::mt19937 rng(11);
  std::vector<std::vector<uint8_t>> want(300);
  FrameCache cache(20'000, 8);
  cache.resize(300);
  for (int f = 0; f < 300; ++f) {
    Frame fr = makeFrame(f, rng);
    want[f] = fr.blob;
    cache.store(f, std::move(fr.blob), f, fr.ends);
    ASSERT_LE(cache.bytes(), 20'000u);
  }
  EXPECT_GT(cache.evictions(), 0u);
  EXPECT_GT(cache.checkpointInterval(), 8);  // the spacing doubled to fit
  size_t left = 0;
  for (int f = 0; f < 300; ++f)
    if (cache.has(f)) {
      ++left;
      EXPECT_EQ(cache.get(f), want[f]) << "frame " << f;
    }
  EXPECT_GT(left, 10u);
}

// Changes of every shape against the base: single bytes, runs of 1-3 equal bytes between changed
// ones (where a literal must and must not end), changes at the very start and end, blob lengths
// that are not multiples of 8: each frame reads back exactly, and a frame with few changes is
// coded small (the literal scan did not swallow the unchanged bytes).
TEST(FrameCacheDelta, ChangesOfEveryShapeRoundTripAndStaySmall) {
  std::mt19937 rng(2024);
  for (size_t len : {1u, 2u, 3u, 9u, 10u, 11u, 17u, 4099u}) {
    FrameCache cache(0, 64);
    cache.resize(64);
    std::vector<uint8_t> base(len);
    for (auto& b : base) b = static_cast<uint8_t>(rng());
    std::vector<std::vector<uint8_t>> want(64);
    for (int f = 0; f < 64; ++f) {
      std::vector<uint8_t> b = base;
      if (f > 0) {
        const int kind = f % 4;
        for (size_t k = 0; k < len; ++k) {
          const bool change = kind == 0   ? rng() % 7 == 0                      // scattered
                              : kind == 1 ? (k / (1 + rng() % 3)) % 2 == 0      // short alternations
                              : kind == 2 ? (k == 0 || k + 1 == len)            // the two ends only
                                          : (k % 8 < 5);                        // float-like: low bytes move
          if (change) b[k] = static_cast<uint8_t>(b[k] + 1 + rng() % 255);
        }
      }
      want[f] = b;
      cache.store(f, b, f);
    }
    for (int f = 0; f < 64; ++f) ASSERT_EQ(cache.get(f), want[f]) << "length " << len << " frame " << f;
    if (len == 4099) {
      // Frame 2 changes two bytes: its delta is a few header bytes, not a copy of the blob.
      FrameCache one(0, 64);
      one.resize(3);
      one.store(0, want[0], 0);
      one.store(2, want[2], 2);
      EXPECT_LT(one.bytes() - CacheArena::rounded(want[0].size()) - sizeof(uint32_t), 64u);
      // One changed byte in every 16: each literal is that byte alone (three bytes of stream per
      // change: two one-byte varints and the byte), so the delta is under 3.1 bytes per change.
      std::vector<uint8_t> sparse = want[0];
      for (size_t k = 5; k < sparse.size(); k += 16) sparse[k] ^= 0x41;
      const size_t before = one.bytes();
      one.store(1, sparse, 1);
      const size_t delta = one.bytes() - before;
      EXPECT_EQ(one.get(1), sparse);
      EXPECT_LT(static_cast<double>(delta), 3.1 * static_cast<double>(sparse.size() / 16) + 16.0);
    }
  }
}

TEST(FrameCacheDelta, SegmentEndsMustCoverTheBlob) {
  FrameCache cache;
  cache.resize(2);
  const uint32_t ends[] = {3, 5};
  EXPECT_THROW(cache.store(0, std::vector<uint8_t>(9, 0), 0, ends), std::logic_error);
  EXPECT_FALSE(cache.has(0));
}

// A segment whose length changed since its base (a list that gained or lost an element) is coded
// against the base segment's start and end: inserting or removing 16 bytes anywhere in a 1 KB list
// costs little more than those bytes, and lengths of every relation to the base (empty, shorter,
// longer, more than twice as long) with random contents read back exactly.
TEST(FrameCacheDelta, AListThatGrewOrShrankIsCodedAgainstBothEndsOfItsBase) {
  std::mt19937 rng(5);
  std::vector<uint8_t> list(1024);
  for (auto& b : list) b = static_cast<uint8_t>(rng());
  const uint32_t fixedLen = 200;
  std::vector<uint8_t> fixed(fixedLen, 7);
  auto frameOf = [&](const std::vector<uint8_t>& l) {
    Frame fr;
    fr.blob = fixed;
    fr.ends.push_back(fixedLen);
    fr.blob.insert(fr.blob.end(), l.begin(), l.end());
    fr.ends.push_back(static_cast<uint32_t>(fr.blob.size()));
    return fr;
  };
  auto deltaBytes = [&](const std::vector<uint8_t>& changed) {
    FrameCache c(0, 64);
    c.resize(2);
    Frame base = frameOf(list), next = frameOf(changed);
    c.store(0, base.blob, 0, base.ends);
    const size_t before = c.bytes();
    c.store(1, next.blob, 1, next.ends);
    EXPECT_EQ(c.deltaFrames(), 1u);
    EXPECT_EQ(c.get(1), next.blob);
    return c.bytes() - before;
  };
  for (size_t at : {size_t{0}, size_t{8}, size_t{500}, size_t{1003}, size_t{1024}}) {
    std::vector<uint8_t> grown = list;
    std::vector<uint8_t> extra(16);
    for (auto& b : extra) b = static_cast<uint8_t>(rng());
    grown.insert(grown.begin() + static_cast<std::ptrdiff_t>(at), extra.begin(), extra.end());
    EXPECT_LT(deltaBytes(grown), 16u + 48u) << "16 bytes inserted at " << at;
    if (at + 16 <= list.size()) {
      std::vector<uint8_t> shrunk = list;
      shrunk.erase(shrunk.begin() + static_cast<std::ptrdiff_t>(at), shrunk.begin() + static_cast<std::ptrdiff_t>(at + 16));
      EXPECT_LT(deltaBytes(shrunk), 48u) << "16 bytes removed at " << at;
    }
  }
  // Random lengths against random bases, including the empty list and lists over twice the base.
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<uint8_t> a(rng() % 70), b(rng() % 4 == 0 ? 0 : rng() % 150);
    for (auto& x : a) x = static_cast<uint8_t>(rng() % 3);  // few values: many chance matches
    for (auto& x : b) x = static_cast<uint8_t>(rng() % 3);
    if (trial % 2) {
      // Longer lists, b an edited copy of a: runs of unchanged words between scattered changes.
      a.resize(rng() % 600);
      for (auto& x : a) x = static_cast<uint8_t>(rng());
      b = a;
      const size_t at = b.empty() ? 0 : rng() % b.size();
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), rng() % 40, static_cast<uint8_t>(rng()));
      for (auto& x : b)
        if (rng() % 23 == 0) x = static_cast<uint8_t>(rng());
      if (b.size() == a.size()) b.push_back(1);
    }
    FrameCache c(0, 64);
    c.resize(2);
    Frame fa = frameOf(a), fb = frameOf(b);
    c.store(0, fa.blob, 0, fa.ends);
    c.store(1, fb.blob, 1, fb.ends);
    ASSERT_EQ(c.get(1), fb.blob) << "trial " << trial << ": " << a.size() << " -> " << b.size() << " bytes";
  }
}

}  // namespace
}  // namespace gp
