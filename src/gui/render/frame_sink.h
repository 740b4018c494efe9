#pragma once
// Where rendered frames go: a directory of PNGs or an H.264 mp4 made by piping raw RGBA frames
// into ffmpeg (libx264, yuv420p; odd sizes are padded to even by one pixel).
#include <memory>
#include <string>

#include "gui/render/image.h"

namespace gp::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Every frame must have the size given when the sink was opened; throws gp::Error otherwise.
  virtual void write(const Image& frame) = 0;
  // Finishes the output (waits for ffmpeg); throws gp::Error if it failed. Called by the
  // destructor too, where errors are swallowed, so call it yourself to hear about them.
  virtual void close() = 0;
  // "frames/frame_00000.png .. frame_00009.png" or "out.mp4".
  virtual std::string description() const = 0;
  virtual int framesWritten() const = 0;
};

// `out` ending in '/' or naming an existing directory: PNG frames DIR/frame_NNNNN.png, numbered
// from `firstNumber` (so a --frames A:B range keeps its frame numbers); the directory is made if
// missing. Ending in .mp4 (any case): ffmpeg. Anything else: gp::Error. fps: frames per second
// of the video, > 0.
std::unique_ptr<FrameSink> openFrameSink(const std::string& out, int width, int height, double fps,
                                         int firstNumber = 0);

// True if an executable of that name is on PATH.
bool haveProgram(const std::string& name);

}  // namespace gp::render
