#include "agents/frame_cache.h"

#include <bit>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace gp {
namespace {

// Delta coding (see the header). The stream alternates two kinds of run until every segment of the
// new blob is covered:
//   varint a; then, over the a segments' bytes (same lengths as the base's), pairs
//     (varint unchanged, varint literal, literal bytes) until those bytes are covered;
//   varint m; then m segments whose length differs from the base's, each (varint length, varint
//     head, varint tail, pairs as above) coded against a reference of that length: the base
//     segment's first `head` bytes, zeros, and its last `tail` bytes. A list that gained or lost
//     an element keeps its bytes before the change in line with the base's start and those after
//     it in line with the base's end; stored whole, such segments were nearly half of a
//     1,000-actor forest frame's delta.
// Literal bytes are the new bytes themselves, so decoding is a copy of the reference and overwrites.

void putVarint(std::vector<uint8_t>& out, size_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

struct Cursor {
  const uint8_t* p;
  const uint8_t* end;
  size_t varint() {
    size_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p == end) throw std::logic_error("FrameCache: truncated delta");
      const uint8_t b = *p++;
      v |= static_cast<size_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    throw std::logic_error("FrameCache: bad varint in delta");
  }
  const uint8_t* take(size_t n) {
    if (static_cast<size_t>(end - p) < n) throw std::logic_error("FrameCache: truncated delta");
    const uint8_t* q = p;
    p += n;
    return q;
  }
};

// Bytes from the start of a and b that are equal (up to n), a word at a time.
size_t equalPrefix(const uint8_t* a, const uint8_t* b, size_t n) {
  size_t i = 0;
  while (i + 8 <= n) {
    uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    if (x != y) break;
    i += 8;
  }
  while (i < n && a[i] == b[i]) ++i;
  return i;
}

// High bit of each byte of x set where that byte is zero, exactly (no false positives).
uint64_t zeroBytes(uint64_t x) {
  constexpr uint64_t k7f = 0x7f7f7f7f7f7f7f7fULL;
  return ~(((x & k7f) + k7f) | x | k7f);
}

// The first j >= from, with j + 10 <= n, at which bytes j, j+1 and j+2 of a and b are all equal,
// eight positions per step; or the first position the step could not look at. Poses change every
// frame, so literals are long and a byte at a time was a third of storing a 1,000-actor frame.
size_t skipToEqualTriple(const uint8_t* a, const uint8_t* b, size_t from, size_t n) {
  size_t j = from;
  if constexpr (std::endian::native == std::endian::little) {
    auto eq = [&](size_t at) {
      uint64_t x, y;
      std::memcpy(&x, a + at, 8);
      std::memcpy(&y, b + at, 8);
      return zeroBytes(x ^ y);
    };
    while (j + 10 <= n) {
      const uint64_t m = eq(j) & eq(j + 1) & eq(j + 2);  // bit 8k+7: bytes j+k..j+k+2 equal
      if (m) return j + static_cast<size_t>(std::countr_zero(m)) / 8;
      j += 8;
    }
  }
  return j;
}

// Codes n new bytes against n base bytes as (unchanged, literal) pairs. A literal ends at three
// equal bytes in a row (a shorter match costs more in run headers than it saves) or at the end.
void codeAligned(std::vector<uint8_t>& out, const uint8_t* nw, const uint8_t* base, size_t n) {
  size_t i = 0;
  while (i < n) {
    const size_t z = equalPrefix(nw + i, base + i, n - i);
    i += z;
    size_t j = skipToEqualTriple(nw, base, i, n);
    while (j < n) {
      if (nw[j] == base[j]) {
        const size_t run = equalPrefix(nw + j, base + j, std::min<size_t>(3, n - j));
        if (run == 3 || j + run == n) break;
      }
      ++j;
    }
    putVarint(out, z);
    putVarint(out, j - i);
    out.insert(out.end(), nw + i, nw + j);
    i = j;
  }
}

uint32_t segStart(std::span<const uint32_t> ends, size_t s) { return s == 0 ? 0 : ends[s - 1]; }

// Bytes of the 8 at a and b that differ.
int differing8(const uint8_t* a, const uint8_t* b) {
  uint64_t x, y;
  std::memcpy(&x, a, 8);
  std::memcpy(&y, b, 8);
  return 8 - std::popcount(zeroBytes(x ^ y));
}

struct Split {
  size_t head, tail;
};

// Where a segment of ln bytes coded against a base segment of la bytes (ln != la) changes from
// lining up with the base's start to lining up with its end: the head, a multiple of 8 within the
// range where head + tail == ln, after which the fewest bytes differ. Cost(head) = bytes of
// [0, head) differing from the base's start + bytes of [head, ln) differing from its end; one pass
// over the words keeps the running difference of the two alignments' counts.
Split chooseSplit(const uint8_t* nw, size_t ln, const uint8_t* base, size_t la) {
  if (ln > 2 * la) return {la, la};  // the base fits at both ends with new bytes between
  const size_t lo = ln > la ? ln - la : 0, hi = std::min(la, ln);
  auto tailBase = [&](size_t i) { return base + (i + la - ln); };  // nw[i]'s partner at the end (i >= lo)
  size_t bestHead = lo;
  ptrdiff_t run = 0, best = 0;  // sum over [lo, h) of (head differences - tail differences)
  size_t h = (lo + 7) / 8 * 8;
  for (size_t i = lo; i < h && i < hi; ++i) run += (nw[i] != base[i]) - (nw[i] != *tailBase(i));
  if (h <= hi && run < best) {
    best = run;
    bestHead = h;
  }
  for (; h + 8 <= hi; h += 8) {
    run += differing8(nw + h, base + h) - differing8(nw + h, tailBase(h));
    if (run < best) {
      best = run;
      bestHead = h + 8;
    }
  }
  return {bestHead, ln - bestHead};
}

// The reference a length-changed segment is coded against (see the top).
void buildReference(std::vector<uint8_t>& ref, size_t ln, const uint8_t* base, size_t la, Split sp) {
  ref.assign(ln, 0);
  std::memcpy(ref.data(), base, sp.head);
  std::memcpy(ref.data() + ln - sp.tail, base + la - sp.tail, sp.tail);
}

void encode(std::vector<uint8_t>& out, std::vector<uint8_t>& ref, std::span<const uint8_t> nw,
            std::span<const uint32_t> nEnds, std::span<const uint8_t> base, std::span<const uint32_t> bEnds) {
  const size_t k = nEnds.size();
  size_t s = 0;
  while (s < k) {
    size_t a = s;
    while (a < k && nEnds[a] - segStart(nEnds, a) == bEnds[a] - segStart(bEnds, a)) ++a;
    putVarint(out, a - s);
    if (a > s) {
      const uint32_t n0 = segStart(nEnds, s), b0 = segStart(bEnds, s);
      codeAligned(out, nw.data() + n0, base.data() + b0, nEnds[a - 1] - n0);
    }
    size_t m = a;
    while (m < k && nEnds[m] - segStart(nEnds, m) != bEnds[m] - segStart(bEnds, m)) ++m;
    putVarint(out, m - a);
    for (size_t q = a; q < m; ++q) {
      const uint32_t q0 = segStart(nEnds, q), b0 = segStart(bEnds, q);
      const size_t ln = nEnds[q] - q0, la = bEnds[q] - b0;
      const Split sp = chooseSplit(nw.data() + q0, ln, base.data() + b0, la);
      putVarint(out, ln);
      putVarint(out, sp.head);
      putVarint(out, sp.tail);
      buildReference(ref, ln, base.data() + b0, la, sp);
      codeAligned(out, nw.data() + q0, ref.data(), ln);
    }
    s = m;
  }
}

void decode(std::vector<uint8_t>& out, std::span<const uint8_t> code, uint32_t rawSize,
            std::span<const uint8_t> base, std::span<const uint32_t> bEnds) {
  out.resize(rawSize);
  Cursor c{code.data(), code.data() + code.size()};
  const size_t k = bEnds.size();
  size_t s = 0, o = 0;
  // Overwrites the reference already at out[o, o + n) with the pairs' literals.
  auto applyPairs = [&](size_t n) {
    size_t i = 0;
    while (i < n) {
      const size_t same = c.varint();
      if (same > n - i) throw std::logic_error("FrameCache: delta run overruns its segment");
      i += same;
      const size_t lit = c.varint();
      if (lit > n - i) throw std::logic_error("FrameCache: delta literal overruns its run");
      std::memcpy(out.data() + o + i, c.take(lit), lit);
      i += lit;
    }
    o += n;
  };
  while (s < k) {
    const size_t a = c.varint();
    if (a > k - s) throw std::logic_error("FrameCache: delta names more segments than the base has");
    if (a > 0) {
      const uint32_t b0 = segStart(bEnds, s), n = bEnds[s + a - 1] - b0;
      if (n > out.size() - o) throw std::logic_error("FrameCache: delta overruns its frame");
      std::memcpy(out.data() + o, base.data() + b0, n);
      applyPairs(n);
      s += a;
    }
    const size_t m = c.varint();
    if (m > k - s) throw std::logic_error("FrameCache: delta names more segments than the base has");
    for (size_t q = s; q < s + m; ++q) {
      const uint32_t b0 = segStart(bEnds, q);
      const size_t la = bEnds[q] - b0, len = c.varint(), head = c.varint(), tail = c.varint();
      if (len > out.size() - o) throw std::logic_error("FrameCache: delta overruns its frame");
      if (head > std::min(la, len) || tail > std::min(la, len - head))
        throw std::logic_error("FrameCache: delta's reference does not fit its segment");
      uint8_t* at = out.data() + o;
      std::memcpy(at, base.data() + b0, head);
      std::memset(at + head, 0, len - head - tail);
      std::memcpy(at + len - tail, base.data() + b0 + la - tail, tail);
      applyPairs(len);
    }
    s += m;
    if (a == 0 && m == 0 && s < k) throw std::logic_error("FrameCache: empty run in delta");
  }
  if (o != rawSize || c.p != c.end) throw std::logic_error("FrameCache: delta does not match its frame's size");
}

}  // namespace

FrameCache::FrameCache(size_t budgetBytes, int checkpointInterval)
    : budget_(budgetBytes), interval_(checkpointInterval < 1 ? 1 : checkpointInterval) {
  setBudget(budgetBytes, 0);
}

void FrameCache::resize(int frames) {
  dropFrom(frames);
  entries_.resize(static_cast<size_t>(frames));
}

// What the allocator handed out for the entry, so the budget bounds the memory really held.
size_t FrameCache::footprint(const Entry& e) const {
  return CacheArena::rounded(e.size) + e.segEnds.capacity() * sizeof(uint32_t);
}

void FrameCache::setData(Entry& e, std::span<const uint8_t> bytes) {
  e.data = arena_.allocate(bytes.size());
  e.size = static_cast<uint32_t>(bytes.size());
  if (!bytes.empty()) std::memcpy(e.data, bytes.data(), bytes.size());
}

void FrameCache::drop(int f) {
  Entry& e = entries_[f];
  if (!e.stored) return;
  if (e.dependents > 0) {
    // Frames coded against this one lie after it, within one checkpoint interval (which only grows).
    std::vector<int> deps;
    for (auto it = cached_.upper_bound(f); it != cached_.end() && *it < f + interval_; ++it)
      if (entries_[*it].base == f) deps.push_back(*it);
    for (int d : deps) drop(d);
  }
  if (e.base >= 0) {
    --entries_[e.base].dependents;
    --deltas_;
  }
  bytes_ -= footprint(e);
  rawBytes_ -= e.rawSize;
  arena_.release(e.data, e.size);
  e = Entry{};
  cached_.erase(f);
  evictable_.erase(f);
}

void FrameCache::store(int frame, std::span<const uint8_t> blob, int shownFrame, std::span<const uint32_t> segmentEnds) {
  if (frame < 0 || frame >= static_cast<int>(entries_.size())) return;
  if (has(frame)) drop(frame);
  const uint32_t whole[1] = {static_cast<uint32_t>(blob.size())};
  std::span<const uint32_t> ends = segmentEnds.empty() ? std::span<const uint32_t>(whole) : segmentEnds;
  if (ends.back() != blob.size()) throw std::logic_error("FrameCache::store: segment ends do not cover the blob");

  Entry e;
  e.rawSize = static_cast<uint32_t>(blob.size());
  e.stored = true;
  const int b = frame - frame % interval_;
  if (b != frame && has(b) && entries_[b].base < 0 && entries_[b].segEnds.size() == ends.size()) {
    code_.clear();
    encode(code_, ref_, blob, ends, bytesOf(entries_[b]), entries_[b].segEnds);
    if (code_.size() < blob.size()) {
      setData(e, code_);  // exact size
      e.base = b;
      ++entries_[b].dependents;
      ++deltas_;
    }
  }
  if (e.base < 0) {
    setData(e, blob);
    e.segEnds.assign(ends.begin(), ends.end());
  }
  bytes_ += footprint(e);
  rawBytes_ += e.rawSize;
  entries_[frame] = std::move(e);
  cached_.insert(frame);
  if (!isCheckpoint(frame)) evictable_.insert(frame);
  enforce(shownFrame);
}

std::span<const uint8_t> FrameCache::view(int frame, std::vector<uint8_t>& scratch) const {
  const Entry& e = entries_[frame];
  if (e.base < 0) return bytesOf(e);
  const Entry& b = entries_[e.base];
  decode(scratch, bytesOf(e), e.rawSize, bytesOf(b), b.segEnds);
  return scratch;
}

std::vector<uint8_t> FrameCache::get(int frame) const {
  std::vector<uint8_t> scratch;
  const auto v = view(frame, scratch);
  return std::vector<uint8_t>(v.begin(), v.end());
}

void FrameCache::dropFrom(int frame) {
  if (frame < 0) frame = 0;
  while (!cached_.empty() && *cached_.rbegin() >= frame) drop(*cached_.rbegin());
}

int FrameCache::latestAtOrBefore(int frame) const {
  auto it = cached_.upper_bound(frame);
  if (it == cached_.begin()) return -1;
  return *std::prev(it);
}

void FrameCache::setBudget(size_t bytes, int shownFrame) {
  budget_ = bytes;
  // Evicted frames' pages are kept for the frames that replace them, up to an eighth of the
  // budget; beyond that they go back to the system (the process held 1.6-2x the budget in the
  // 1,000-actor crowd while freed memory was kept without bound).
  arena_.setKeep(bytes ? bytes / 8 : size_t{256} << 20);
  enforce(shownFrame);
}

void FrameCache::enforce(int shownFrame) {
  if (budget_ == 0) return;
  while (bytes_ > budget_) {
    if (evictable_.empty()) {
      // A single frame larger than the budget: keep nothing but what was just asked for.
      if (cached_.size() <= 1 || interval_ > (1 << 28)) return;
      interval_ *= 2;
      for (int f : cached_)
        if (!isCheckpoint(f)) evictable_.insert(f);
      continue;
    }
    const int lo = *evictable_.begin(), hi = *evictable_.rbegin();
    const int victim = std::abs(lo - shownFrame) >= std::abs(hi - shownFrame) ? lo : hi;
    drop(victim);
    ++evictions_;
  }
}

}  // namespace gp
