#include "agents/scene/background_compute.h"

#include <algorithm>
#include <chrono>

namespace gp {

BackgroundCompute::BackgroundCompute(Document& doc, FrameHook hook, bool startHeld) : doc_(doc), hook_(std::move(hook)) {
  ready_ = doc_.framesReady();
  hold_ = startHeld;
  worker_ = std::thread([this] { run(); });
}

BackgroundCompute::~BackgroundCompute() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void BackgroundCompute::lookAt(int frame) {
  if (lookAt_.exchange(frame) != frame) cv_.notify_all();
}

void BackgroundCompute::request(int frame) {
  if (request_.exchange(frame) != frame) cv_.notify_all();
}

void BackgroundCompute::hold(bool on) {
  if (hold_.exchange(on) != on) cv_.notify_all();
}

std::unique_lock<std::mutex> BackgroundCompute::lock() {
  ++waiting_;
  std::unique_lock<std::mutex> l(m_);
  --waiting_;
  failed_ = false;
  cv_.notify_all();  // an edit made under this lock changes what is stale
  return l;
}

std::unique_lock<std::mutex> BackgroundCompute::tryLock() {
  std::unique_lock<std::mutex> l(m_, std::try_to_lock);
  if (l.owns_lock()) failed_ = false, cv_.notify_all();
  return l;
}

void BackgroundCompute::publishReady() { ready_.store(doc_.framesReady(), std::memory_order_release); }

void BackgroundCompute::run() {
  std::unique_lock<std::mutex> l(m_);
  while (!stop_) {
    publishReady();
    Timeline& t = doc_.sim().timeline();
    const int n = doc_.scene().frames;
    const int look = std::clamp(lookAt_.load(), 0, n - 1);
    int req = request_.load();
    bool worked = false;
    try {
      if (failed_) {
        // A frame that cannot be computed (an agent threw): nothing more until the next edit.
      } else if (req >= 0 && req < n && req < t.validEnd()) {
        request_.compare_exchange_strong(req, -1);
        t.goTo(req);
        if (hook_) hook_(req), ++hooks_;
        worked = true;
      } else if (look < t.validEnd() && (lastHooked_ != look || hookedRevision_ != doc_.revision())) {
        t.goTo(look);
        if (hook_) hook_(look), ++hooks_;
        lastHooked_ = look;
        hookedRevision_ = doc_.revision();
        worked = true;
      } else if (!hold_ && t.validEnd() < n) {
        busy_ = true;
        const int target = t.validEnd() <= look ? look : n - 1;
        t.stepTowards(target, 1);
        ++computed_;
        worked = true;
      }
    } catch (const std::exception& e) {
      failed_ = true;
      error_ = e.what();
    }
    if (worked) {
      publishReady();
      // Between frames: let a waiting caller have the lock before the next frame.
      while (waiting_.load() > 0 && !stop_) {
        l.unlock();
        std::this_thread::yield();
        l.lock();
      }
      continue;
    }
    busy_ = false;
    // Woken by lookAt/request/hold/lock; the timeout covers a wake-up sent between the checks
    // above and this wait.
    cv_.wait_for(l, std::chrono::milliseconds(20));
  }
  busy_ = false;
}

}  // namespace gp
