#pragma once
// The authoring application's window: GLFW + OpenGL 3.3 core + Dear ImGui 1.86, showing a
// ViewerModel with the same Renderer as `geppetto render`. Mouse: left-drag orbits, right- or
// middle-drag (or shift+left) pans, wheel zooms, a left click picks (selects and tells the model).
// Keys: space play/pause, left/right step, Home first frame, F frame the selection, G grid.
#include <string>

#include "comms/error.h"
#include "gui/viewer_model.h"

namespace gp::gui {

struct ViewerOptions {
  int width = 1280, height = 800;  // window size, pixels
  std::string camera;              // initial camera: "" (the scene's first), NAME, follow:A, face:A
  int startFrame = 0;
  bool startPlaying = false;
  double quitAfterSeconds = 0;     // > 0: close after that much wall time (scripted tests)
  int quitAfterFrames = 0;         // > 0: close after that many UI frames
  std::string screenshotPath;      // non-empty: write the last UI frame there as PNG on closing
  bool logEvents = false;          // print picks and layout on stdout (for xdotool scripts)
  double maxUiFps = 60;            // frame cap: Xvfb does not honour the swap interval
};

// Thrown when there is no display to open a window on (no DISPLAY, or the X server refuses).
class DisplayUnavailable : public Error {
 public:
  using Error::Error;
};

// True if a display is named in the environment (DISPLAY or WAYLAND_DISPLAY).
bool displayNamed();

// Opens the window and runs until it is closed (or a quit option fires); returns 0.
// Throws DisplayUnavailable, or gp::Error if OpenGL 3.3 is not available.
int runViewer(ViewerModel& model, const ViewerOptions& options);

}  // namespace gp::gui
