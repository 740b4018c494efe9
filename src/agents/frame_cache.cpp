#include "agents/frame_cache.h"

#include <bit>
#include <cassert>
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

// Writes the delta into a buffer sized ahead for the worst case (see maxCodeBytes), a pointer bump
// per byte: growing a vector byte by byte was a tenth of storing a frame.
struct Out {
  uint8_t* p;
  void varint(size_t v) {
    while (v >= 0x80) {
      *p++ = static_cast<uint8_t>(v | 0x80);
      v >>= 7;
    }
    *p++ = static_cast<uint8_t>(v);
  }
  void bytes(const uint8_t* src, size_t n) {
    std::memcpy(p, src, n);
    p += n;
  }
};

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

// High bit of each byte of x set where that byte is zero, exactly (no false positives).
uint64_t zeroBytes(uint64_t x) {
  constexpr uint64_t k7f = 0x7f7f7f7f7f7f7f7fULL;
  return ~(((x & k7f) + k7f) | x | k7f);
}

// Codes n new bytes against n base bytes as (unchanged, literal) pairs covering them, a word at a
// time: a literal spans a run of consecutive words that differ from the base's, trimmed to its
// first and last differing bytes, and ends at the first word that is unchanged. Poses and times
// change in most of their words every frame, so the cost is the scan: byte-wise literal ends (a
// literal closed at three equal bytes) stored 10-15% less but took twice as long, a tenth of a
// 1,000-actor frame. Every pair but the last is followed by an unchanged word, so the stream takes
// at most n + 10 * (n / 8 + 2) bytes.
void codeAligned(Out& out, const uint8_t* nw, const uint8_t* base, size_t n) {
  auto diff = [&](size_t at) {
    uint64_t x, y;
    std::memcpy(&x, nw + at, 8);
    std::memcpy(&y, base + at, 8);
    return x ^ y;
  };
  // With the bytes in memory order, the lowest set bit of a word's difference is in its first
  // differing byte; on a big-endian machine, in its last.
  constexpr bool little = std::endian::native == std::endian::little;
  auto lead = [](uint64_t d) { return static_cast<size_t>(little ? std::countr_zero(d) : std::countl_zero(d)) / 8; };
  auto trail = [](uint64_t d) { return static_cast<size_t>(little ? std::countl_zero(d) : std::countr_zero(d)) / 8; };
  size_t i = 0, w = 0;  // i: the first byte not coded yet; w: the word scanned next
  auto emit = [&](size_t lit, size_t end) {
    out.varint(lit - i);
    out.varint(end - lit);
    out.bytes(nw + lit, end - lit);
    i = end;
  };
  while (w + 8 <= n) {
    const uint64_t d = diff(w);
    if (d == 0) {
      w += 8;
      continue;
    }
    const size_t lit = w + lead(d);
    size_t end = w + 8 - trail(d);
    for (w += 8; w + 8 <= n; w += 8) {
      const uint64_t dd = diff(w);
      if (dd == 0) break;
      end = w + 8 - trail(dd);
    }
    if (w + 8 > n) {  // the literal ran into the last bytes: they join it where they differ
      for (size_t t = w; t < n; ++t)
        if (nw[t] != base[t]) end = t + 1;
      w = n;
    }
    emit(lit, end);
  }
  // Fewer than eight bytes left, after an unchanged word (or none at all).
  size_t first = std::max(w, i), last = n;
  while (first < n && nw[first] == base[first]) ++first;
  if (first < n) {
    while (nw[last - 1] == base[last - 1]) --last;
    emit(first, last);
  }
  if (i < n) {
    out.varint(n - i);
    out.varint(0);
  }
}

uint32_t segStart(std::span<const uint32_t> ends, size_t s) { return s == 0 ? 0 : ends[s - 1]; }

// Bytes of the 8 at a and b that differ. The equal bytes' flags are summed by a multiply (into the
// top byte): std::popcount is a library call on the baseline x86-64 this builds for.
int differing8(const uint8_t* a, const uint8_t* b) {
  uint64_t x, y;
  std::memcpy(&x, a, 8);
  std::memcpy(&y, b, 8);
  const uint64_t equal = (zeroBytes(x ^ y) >> 7) * 0x0101010101010101ULL >> 56;
  return 8 - static_cast<int>(equal);
}

struct Split {
  size_t head, tail;
};

// Where a segment of ln bytes coded against a base segment of la bytes (ln != la) changes from
// lining up with the base's start to lining up with its end: the head (the least possible, or a
// multiple of 8 up to the most possible, with head + tail == ln) that leaves the fewest bytes
// differing. Cost(head) = bytes of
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

// An upper bound of encode's output for a blob of `bytes` bytes in `segments` segments: the pairs'
// bound above summed over at most three codeAligned calls per segment (60 bytes of varints beyond
// an eighth of the bytes), and per segment at most seven more varints (its run counts, header and
// middle pair) of at most 5 bytes each.
size_t maxCodeBytes(size_t bytes, size_t segments) { return bytes + 10 * (bytes / 8 + 1) + 100 * (segments + 1); }

// Codes the blob against its base (see the top) into out, which holds maxCodeBytes; returns the
// bytes written.
size_t encode(uint8_t* buffer, std::span<const uint8_t> nw, std::span<const uint32_t> nEnds, std::span<const uint8_t> base,
              std::span<const uint32_t> bEnds) {
  Out out{buffer};
  const size_t k = nEnds.size();
  size_t s = 0;
  while (s < k) {
    size_t a = s;
    while (a < k && nEnds[a] - segStart(nEnds, a) == bEnds[a] - segStart(bEnds, a)) ++a;
    out.varint(a - s);
    if (a > s) {
      const uint32_t n0 = segStart(nEnds, s), b0 = segStart(bEnds, s);
      codeAligned(out, nw.data() + n0, base.data() + b0, nEnds[a - 1] - n0);
    }
    size_t m = a;
    while (m < k && nEnds[m] - segStart(nEnds, m) != bEnds[m] - segStart(bEnds, m)) ++m;
    out.varint(m - a);
    for (size_t q = a; q < m; ++q) {
      const uint32_t q0 = segStart(nEnds, q), b0 = segStart(bEnds, q);
      const size_t ln = nEnds[q] - q0, la = bEnds[q] - b0;
      const uint8_t *n = nw.data() + q0, *b = base.data() + b0;
      const Split sp = chooseSplit(n, ln, b, la);
      out.varint(ln);
      out.varint(sp.head);
      out.varint(sp.tail);
      // The pairs over the reference (head, zeros, tail), coded part by part: the decoder reads
      // them as one run over the segment.
      codeAligned(out, n, b, sp.head);
      if (const size_t mid = ln - sp.head - sp.tail) {
        out.varint(0);
        out.varint(mid);
        out.bytes(n + sp.head, mid);
      }
      codeAligned(out, n + ln - sp.tail, b + la - sp.tail, sp.tail);
    }
    s = m;
  }
  return static_cast<size_t>(out.p - buffer);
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
    // Sized for the largest frame seen, with room to grow, and never initialised: the bound is
    // several times what a delta takes, and only the pages written are touched. (A vector resized
    // to the bound zeroed and copied all of it whenever a growing scene passed its capacity: 11 MB
    // and 2,800 page faults in one frame of the 1,000-actor forest.)
    const size_t bound = maxCodeBytes(blob.size(), ends.size());
    if (codeCapacity_ < bound) {
      codeCapacity_ = bound + bound / 4;
      code_ = std::make_unique_for_overwrite<uint8_t[]>(codeCapacity_);
    }
    const size_t n = encode(code_.get(), blob, ends, bytesOf(entries_[b]), entries_[b].segEnds);
    assert(n <= bound && "FrameCache: a delta outgrew its bound");
    if (n < blob.size()) {
      setData(e, std::span<const uint8_t>(code_.get(), n));  // exact size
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
