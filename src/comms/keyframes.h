#pragma once
// Keyframes<T>: the animator's keys of one comm, and the value and rate of change between them.
// Each key's interpolation applies to the segment that starts at it. Interpolable types (numbers,
// vectors, quaternions) default to linear; Hermite uses Catmull-Rom tangents from the neighbouring
// keys; everything else is held (step). Before the first key the first value holds, after the last
// key the last value holds.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/gtx/quaternion.hpp>

#include "comms/value_traits.h"

namespace gp {

enum class Interp : uint8_t { Step, Linear, Hermite };

// The scalar a value is scaled by when interpolating (float for glm::vec3, double for double).
template <class T, class = void>
struct scalar_of {
  using type = double;
};
template <class T>
struct scalar_of<T, std::enable_if_t<std::is_floating_point_v<T>>> {
  using type = T;
};
template <class T>
struct scalar_of<T, std::enable_if_t<is_glm_vec<T> || is_glm_quat<T>>> {
  using type = typename T::value_type;
};

template <class T>
struct Key {
  int frame = 0;
  T value{};
  Interp interp = Interp::Linear;
};

template <class T>
class Keyframes {
 public:
  const std::vector<Key<T>>& keys() const { return keys_; }
  bool empty() const { return keys_.empty(); }
  size_t size() const { return keys_.size(); }

  // Inserts or replaces the key at `frame`.
  void set(int frame, const T& v, Interp interp) {
    if constexpr (!is_interpolable<T>) interp = Interp::Step;
    auto it = lower(frame);
    if (it != keys_.end() && it->frame == frame) {
      it->value = v;
      it->interp = interp;
    } else {
      keys_.insert(it, Key<T>{frame, v, interp});
    }
  }
  bool remove(int frame) {
    auto it = lower(frame);
    if (it == keys_.end() || it->frame != frame) return false;
    keys_.erase(it);
    return true;
  }
  const Key<T>* at(int frame) const {
    auto it = std::lower_bound(keys_.begin(), keys_.end(), frame,
                               [](const Key<T>& k, int f) { return k.frame < f; });
    return (it != keys_.end() && it->frame == frame) ? &*it : nullptr;
  }
  bool hasKeyAt(int frame) const { return at(frame) != nullptr; }

  // The value at a (possibly fractional) frame. Requires !empty().
  T eval(double frame) const {
    const size_t n = keys_.size();
    if (frame <= keys_.front().frame || n == 1) return keys_.front().value;
    if (frame >= keys_.back().frame) return keys_.back().value;
    const size_t i = segment(frame);
    const Key<T>& a = keys_[i];
    const Key<T>& b = keys_[i + 1];
    const double span = b.frame - a.frame;
    const double s = (frame - a.frame) / span;
    if constexpr (!is_interpolable<T>) {
      return a.value;
    } else {
      switch (a.interp) {
        case Interp::Step: return a.value;
        case Interp::Linear: return lerp(a.value, b.value, s);
        case Interp::Hermite: return hermite(i, s);
      }
      return a.value;
    }
  }

  // Rate of change per frame at `frame`, from the same interpolant (one-sided at a key, taking the
  // segment that starts there). Zero outside the keys and for held values.
  T ratePerFrame(double frame) const {
    if constexpr (!is_interpolable<T> || is_glm_quat<T>) {
      return T{};
    } else {
      const size_t n = keys_.size();
      if (n < 2 || frame < keys_.front().frame || frame >= keys_.back().frame) return T{};
      const size_t i = segment(frame);
      const Key<T>& a = keys_[i];
      const Key<T>& b = keys_[i + 1];
      const double span = b.frame - a.frame;
      const double s = (frame - a.frame) / span;
      using S = scalar_t;
      switch (a.interp) {
        case Interp::Step: return T{};
        case Interp::Linear: return (b.value - a.value) * static_cast<S>(1.0 / span);
        case Interp::Hermite: {
          const T m0 = tangent(i) * static_cast<S>(span), m1 = tangent(i + 1) * static_cast<S>(span);
          const double s2 = s * s;
          const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
          T d = a.value * static_cast<S>(d00) + m0 * static_cast<S>(d10) + b.value * static_cast<S>(d01) +
                m1 * static_cast<S>(d11);
          return d * static_cast<S>(1.0 / span);
        }
      }
      return T{};
    }
  }

  // The first key index whose segment could change when keys in [lo, hi] (frames) change: with
  // Catmull-Rom tangents a key influences the segments up to two keys before it.
  int influenceStart(int frame) const {
    auto it = lower(frame);
    long idx = static_cast<long>(it - keys_.begin()) - 2;
    if (idx <= 0) return 0;
    return keys_[static_cast<size_t>(idx)].frame;
  }

 private:
  using scalar_t = typename scalar_of<T>::type;

  typename std::vector<Key<T>>::iterator lower(int frame) {
    return std::lower_bound(keys_.begin(), keys_.end(), frame,
                            [](const Key<T>& k, int f) { return k.frame < f; });
  }
  typename std::vector<Key<T>>::const_iterator lower(int frame) const {
    return std::lower_bound(keys_.begin(), keys_.end(), frame,
                            [](const Key<T>& k, int f) { return k.frame < f; });
  }
  // Index i with keys[i].frame <= frame < keys[i+1].frame; requires the frame inside the keys.
  size_t segment(double frame) const {
    auto it = std::upper_bound(keys_.begin(), keys_.end(), frame,
                               [](double f, const Key<T>& k) { return f < k.frame; });
    return static_cast<size_t>(it - keys_.begin()) - 1;
  }

  static T lerp(const T& a, const T& b, double s) {
    if constexpr (is_glm_quat<T>) {
      return glm::slerp(a, b, static_cast<typename T::value_type>(s));
    } else {
      return a + (b - a) * static_cast<scalar_t>(s);
    }
  }
  // Catmull-Rom tangent (per frame) at key k, one-sided at the ends.
  T tangent(size_t k) const {
    if constexpr (is_glm_quat<T>) {
      return T{};
    } else {
      const size_t n = keys_.size();
      const size_t lo = k == 0 ? 0 : k - 1;
      const size_t hi = k + 1 >= n ? n - 1 : k + 1;
      if (lo == hi) return T{};
      return (keys_[hi].value - keys_[lo].value) *
             static_cast<scalar_t>(1.0 / (keys_[hi].frame - keys_[lo].frame));
    }
  }
  T hermite(size_t i, double s) const {
    const Key<T>& a = keys_[i];
    const Key<T>& b = keys_[i + 1];
    if constexpr (is_glm_quat<T>) {
      // A smooth rotation between keys: squad through the neighbouring keys.
      const T q0 = keys_[i == 0 ? 0 : i - 1].value, q3 = keys_[std::min(i + 2, keys_.size() - 1)].value;
      const T s1 = glm::intermediate(q0, a.value, b.value), s2 = glm::intermediate(a.value, b.value, q3);
      return glm::normalize(glm::squad(a.value, b.value, s1, s2, static_cast<typename T::value_type>(s)));
    } else {
      const double span = b.frame - a.frame;
      const T m0 = tangent(i) * static_cast<scalar_t>(span), m1 = tangent(i + 1) * static_cast<scalar_t>(span);
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      return a.value * static_cast<scalar_t>(h00) + m0 * static_cast<scalar_t>(h10) +
             b.value * static_cast<scalar_t>(h01) + m1 * static_cast<scalar_t>(h11);
    }
  }

  std::vector<Key<T>> keys_;
};

}  // namespace gp
