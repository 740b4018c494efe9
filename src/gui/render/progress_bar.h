#pragma once
// A one-line terminal progress bar for long renders and simulations: frames done, frames per
// second and time left. Silent when its stream is not a terminal (logs, CI, pipes).
#include <chrono>
#include <cstdio>
#include <string>

namespace gp::render {

class ProgressBar {
 public:
  // total: frames expected, >= 1. out: the stream drawn on (stdout by default).
  ProgressBar(std::string label, int total, std::FILE* out = stdout);
  // Forces drawing on or off (tests, --progress flags).
  void setEnabled(bool on) { enabled_ = on; }
  bool enabled() const { return enabled_; }
  // Frames finished so far; redraws at most 10 times a second (and always at the end).
  void update(int done);
  // Draws the final state and ends the line.
  void finish();
  // The text of the bar for `done` frames after `seconds` (no carriage return). Public so it can
  // be tested without a terminal.
  std::string text(int done, double seconds, int width = 30) const;

 private:
  std::string label_;
  int total_;
  std::FILE* out_;
  bool enabled_;
  bool finished_ = false;
  int last_ = 0;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace gp::render
