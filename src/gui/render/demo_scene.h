#pragma once
// A built-in scene for `geppetto render` and `geppetto view` until scene files are connected,
// and for the renderer's own checks: a street corner with boxes and a post, and one stand-in
// figure ("walker") circling them while its gaze ray points at the red box.
#include "gui/render/camera_rig.h"
#include "gui/render/render_scene.h"

namespace gp::render {

struct DemoFrame {
  RenderScene scene;      // camera = the default camera
  CameraTargets cameras;  // "main", "top"; actor "walker"
};

constexpr int kDemoFrameCount = 150;   // frames
constexpr double kDemoFps = 30.0;      // frames per second

// The scene at `frame` (0-based; any integer, the motion is periodic).
DemoFrame demoFrame(int frame);

}  // namespace gp::render
