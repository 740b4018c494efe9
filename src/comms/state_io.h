#pragma once
// StateWriter/StateReader: the byte blobs the frame cache keeps. Every stateful comm and agent
// appends its per-frame state in a fixed order and reads it back in the same order.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace gp {

class StateWriter {
 public:
  explicit StateWriter(std::vector<uint8_t>& out) : out_(out) {}
  void raw(const void* p, size_t n) {
    if (n == 0) return;  // an empty vector's data() may be null
    // Most writes are a few bytes: grow by doubling and copy, rather than a range insert per write.
    const size_t s = out_.size();
    if (out_.capacity() - s < n) out_.reserve(std::max(out_.capacity() * 2, s + n));
    out_.resize(s + n);
    std::memcpy(out_.data() + s, p, n);
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&v, sizeof(T));
  }
  size_t size() const { return out_.size(); }

 private:
  std::vector<uint8_t>& out_;
};

class StateReader {
 public:
  StateReader(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
  void raw(void* dst, size_t n) {
    if (n == 0) return;
    if (static_cast<size_t>(end_ - p_) < n) throw std::logic_error("StateReader: blob too short");
    std::memcpy(dst, p_, n);
    p_ += n;
  }
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    raw(&v, sizeof(T));
    return v;
  }
  template <class T>
  void pod(T& v) {
    raw(&v, sizeof(T));
  }
  bool atEnd() const { return p_ == end_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

}  // namespace gp
