#pragma once
// The kernel's keyed random generator. Every random number is a pure function of
// (scene seed, owner, stream, frame, draw): no global state, no time, no addresses. So a frame
// recomputed after any edit draws exactly the numbers it drew before (if its inputs are the same),
// and a fresh run reproduces an edited one bit for bit.
#include <cmath>
#include <cstdint>
#include <string_view>

namespace gp {

// SplitMix64's finaliser: a bijective 64-bit mix with good avalanche.
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A stable 64-bit id for a name (FNV-1a), used as an owner or stream key.
constexpr uint64_t nameKey(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// The n-th random 64-bit word of (seed, owner, stream, frame).
constexpr uint64_t keyedRandom(uint64_t seed, uint64_t owner, uint64_t stream, int64_t frame, uint64_t draw) {
  uint64_t h = mix64(seed ^ 0x5851f42d4c957f2dULL);
  h = mix64(h ^ owner);
  h = mix64(h ^ (stream * 0x2545f4914f6cdd1dULL));
  h = mix64(h ^ static_cast<uint64_t>(frame));
  return mix64(h ^ (draw * 0xd1342543de82ef95ULL));
}

// Converts a random word to [0, 1) with 53 bits.
inline double unitDouble(uint64_t w) { return static_cast<double>(w >> 11) * 0x1.0p-53; }

class RandomSource;  // implemented by Timeline: the seed, the frame, and an epoch per computation

// A stream of random numbers for one owner and purpose. The draw counter restarts at 0 each time
// a frame is (re)computed, so the k-th draw of a frame is always the same number.
class RandomStream {
 public:
  RandomStream() = default;
  RandomStream(const RandomSource* src, uint64_t owner, uint64_t stream) : src_(src), owner_(owner), stream_(stream) {}

  uint64_t bits();
  double uniform() { return unitDouble(bits()); }                   // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool chance(double p) { return uniform() < p; }                   // true with probability p
  int below(int n) { return n <= 0 ? 0 : static_cast<int>(uniform() * n); }  // [0, n)
  // Standard normal by Box-Muller (two draws per sample, no cached spare: restartable per frame).
  double normal(double mean = 0.0, double sd = 1.0) {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return mean + sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  const RandomSource* src_ = nullptr;
  uint64_t owner_ = 0, stream_ = 0;
  uint64_t epoch_ = ~0ULL, draw_ = 0;
};

class RandomSource {
 public:
  virtual ~RandomSource() = default;
  virtual uint64_t seed() const = 0;
  virtual int currentFrame() const = 0;
  virtual uint64_t epoch() const = 0;  // changes every time a frame computation starts
};

inline uint64_t RandomStream::bits() {
  if (src_->epoch() != epoch_) {
    epoch_ = src_->epoch();
    draw_ = 0;
  }
  return keyedRandom(src_->seed(), owner_, stream_, src_->currentFrame(), draw_++);
}

}  // namespace gp
