#pragma once
// StateWriter/StateReader: the byte blobs the frame cache keeps. Every stateful comm and agent
// appends its per-frame state in a fixed order and reads it back in the same order.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace gp {

// Appends to `out` from its current end. The writer grows the vector ahead of what it has
// written, in steps of kStep bytes: a std::vector<uint8_t>'s resize zero-fills and is an
// out-of-line call, and the snapshot writes a frame's megabytes a few bytes at a time (per write,
// it cost more than the copy). So `out` has its final size once the writer is finished - by
// finish() or its destruction; until then it may hold zeroed spare bytes past size().
class StateWriter {
 public:
  explicit StateWriter(std::vector<uint8_t>& out) : out_(out), size_(out.size()) {}
  ~StateWriter() { finish(); }
  StateWriter(const StateWriter&) = delete;
  StateWriter& operator=(const StateWriter&) = delete;

  void raw(const void* p, size_t n) {
    if (n == 0) return;  // an empty vector's data() may be null
    if (out_.size() - size_ < n) grow(n);
    std::memcpy(out_.data() + size_, p, n);
    size_ += n;
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&v, sizeof(T));
  }
  size_t size() const { return size_; }  // bytes in `out`, the ones written included
  // Trims `out` to the bytes written. Writing may go on afterwards.
  void finish() { out_.resize(size_); }

 private:
  static constexpr size_t kStep = 64 * 1024;  // bytes the vector grows by at least
  void grow(size_t n) {
    const size_t target = size_ + std::max(n, kStep);
    if (target > out_.capacity()) out_.reserve(std::max(out_.capacity() * 2, target));
    out_.resize(target);
  }
  std::vector<uint8_t>& out_;
  size_t size_;  // bytes of `out` in use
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
