#include "gui/playback.h"

#include <algorithm>

namespace gp::gui {

Playback::Playback(int frameCount, double fps) : count_(std::max(1, frameCount)), fps_(fps > 0 ? fps : 25.0) {}

void Playback::play() {
  // Playing from the last frame without loop would stop at once: start again from the top.
  if (!loop && frame_ >= count_ - 1) frame_ = 0;
  playing_ = true;
  accum_ = 0.0;
}

void Playback::step(int delta) {
  pause();
  frame_ = std::clamp(frame_ + delta, 0, count_ - 1);
}

void Playback::seek(int frame) {
  frame_ = std::clamp(frame, 0, count_ - 1);
  accum_ = 0.0;
}

void Playback::setFrameCount(int frameCount) {
  count_ = std::max(1, frameCount);
  frame_ = std::min(frame_, count_ - 1);
}

bool Playback::advance(double dt, int ready) {
  waiting_ = false;
  if (!playing_ || dt <= 0.0) return false;
  accum_ += std::min(dt, 0.25) * fps_;
  const int before = frame_;
  while (accum_ >= 1.0) {
    int next = frame_ + 1;
    if (next >= count_) {
      if (!loop) {
        pause();
        break;
      }
      next = 0;
    }
    if (next >= ready && next != 0) {
      waiting_ = true;
      accum_ = 0.0;
      break;
    }
    frame_ = next;
    accum_ -= 1.0;
  }
  return frame_ != before;
}

}  // namespace gp::gui
