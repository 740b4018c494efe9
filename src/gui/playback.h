#pragma once
// The timeline's transport: the current frame, play/pause, step, loop and scrub, advanced by
// wall-clock time at the scene's frame rate. Playback never enters a frame that is not ready
// yet (not computed); it waits at the edge of the ready range until the simulation catches up.
// Pure logic, so it is tested without a window.

namespace gp::gui {

class Playback {
 public:
  // frameCount >= 1 frames; fps > 0 frames per second.
  Playback(int frameCount, double fps);

  int frame() const { return frame_; }
  int frameCount() const { return count_; }
  double fps() const { return fps_; }
  bool playing() const { return playing_; }
  // True while playing but held at the end of the ready range.
  bool waiting() const { return waiting_; }
  bool loop = true;  // at the last frame, go back to 0 (otherwise stop)

  void play();
  void pause() { playing_ = false, waiting_ = false, accum_ = 0.0; }
  void toggle() { playing_ ? pause() : play(); }
  // Moves by `delta` frames (clamped to the scene, not to the ready range: stepping into a stale
  // frame asks for it to be computed) and pauses.
  void step(int delta);
  // Jumps to a frame (scrubbing), clamped to [0, frameCount-1]; keeps playing if playing.
  void seek(int frame);
  // Advances by `dt` seconds of wall time; frames at or after `ready` are not entered. Returns
  // true if the frame changed. A long stall (dt > 0.25 s) drops the time rather than racing.
  bool advance(double dt, int ready);
  // Changes the scene length (an edit) keeping the frame if it still exists.
  void setFrameCount(int frameCount);

 private:
  int count_;
  double fps_;
  int frame_ = 0;
  bool playing_ = false, waiting_ = false;
  double accum_ = 0.0;  // frames of time not yet spent
};

}  // namespace gp::gui
