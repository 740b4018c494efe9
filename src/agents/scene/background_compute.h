#pragma once
// BackgroundCompute: a Document's stale frames computed on a worker thread, so that the thread
// that draws the interface never waits for the simulation (issue 8: under 5 ms per UI frame with
// 100 actors, where one frame alone takes longer than that).
//
// Rules of sharing, which keep it simple:
//  * the worker touches only the Simulation (the timeline and its agents), and only while holding
//    the lock; it computes one frame at a time and lets a waiting caller in between frames;
//  * everything else in the Document (the description, the undo history, the path) is written only
//    by the owning thread, which may read it without the lock;
//  * the owning thread takes lock() to edit or to read the simulation (menus, picking, saving
//    state); it waits at most for the frame the worker is in the middle of. hold(true) parks the
//    worker between frames while a menu reads the simulation every UI frame.
// The hook runs on the worker, with the lock held and the timeline showing the frame: for the
// frame being looked at (as soon as it is computed) and for frames asked for with request(). The
// viewer uses it to turn a frame into something it can draw without the simulation.
// Determinism is untouched: frames are computed by the same Timeline calls, in the same order of
// agents, whichever thread makes them.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "agents/scene/document.h"

namespace gp {

class BackgroundCompute {
 public:
  using FrameHook = std::function<void(int frame)>;
  // startHeld: the worker starts parked (as after hold(true)), so a caller can set what to look at
  // before any frame is computed; otherwise it starts computing at once.
  BackgroundCompute(Document& doc, FrameHook hook, bool startHeld = false);
  ~BackgroundCompute();  // stops after the current frame and joins
  BackgroundCompute(const BackgroundCompute&) = delete;
  BackgroundCompute& operator=(const BackgroundCompute&) = delete;

  // The frame being looked at (clamped to the scene): stale frames up to it first, then ahead.
  void lookAt(int frame);
  // The hook is called for `frame` as soon as the worker is free and the frame is computed.
  void request(int frame);
  // Exclusive access to the simulation (after the worker's current frame). After an edit made
  // under it, the worker starts on the new stale frames when the lock is released.
  std::unique_lock<std::mutex> lock();
  // The lock if it is free right now (owns_lock() false otherwise): never waits.
  std::unique_lock<std::mutex> tryLock();
  // true: no frame is computed until hold(false) (the current one is finished).
  void hold(bool on);
  // Frames [0, n) computed and current, as of the worker's last frame or the last lock release.
  int framesReady() const { return ready_.load(std::memory_order_acquire); }
  bool busy() const { return busy_.load(std::memory_order_acquire); }
  // The error of a frame that could not be computed (the worker then waits for the next lock,
  // i.e. the next edit). Call with the lock held.
  const std::string& error() const { return error_; }
  bool failed() const { return failed_; }
  // Counters for tests and benchmarks.
  long framesComputed() const { return computed_.load(); }
  long hookCalls() const { return hooks_.load(); }

 private:
  void run();
  void publishReady();

  Document& doc_;
  FrameHook hook_;
  std::mutex m_;
  std::condition_variable cv_;
  std::atomic<int> lookAt_{0}, request_{-1}, waiting_{0}, ready_{0};
  std::atomic<bool> hold_{false}, stop_{false}, busy_{false};
  std::atomic<long> computed_{0}, hooks_{0};
  int lastHooked_ = -1;             // the looked-at frame the hook was last called for, and
  uint64_t hookedRevision_ = ~0ull;  // the document's revision then (under the lock)
  bool failed_ = false;  // under the lock
  std::string error_;    // under the lock
  std::thread worker_;
};

}  // namespace gp
