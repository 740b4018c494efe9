#pragma once
// The seam between a scene and the renderer, shared by `geppetto render` and `geppetto view`:
// what there is to draw (length, frame rate) and the RenderScene of one frame: a scene file's
// World objects and mannequins at that frame, or the built-in demo when no scene is given.
#ifdef GEPPETTO_HAVE_GUI
#include <glm/glm.hpp>
#include <memory>
#include <string>

#include "gui/render/demo_scene.h"

namespace gp {
class Simulation;
}

namespace gp::cli {

struct SceneDrawState;  // a running Simulation plus the meshes built for it

struct RenderSource {
  std::string scenePath;  // empty = the built-in demo
  std::shared_ptr<SceneDrawState> state;
  int frameCount = render::kDemoFrameCount;
  double fps = render::kDemoFps;  // frames per second
};

// Opens a scene for drawing; throws gp::Error for a file that cannot be drawn.
RenderSource openRenderSource(const std::string& scenePath);
// Draws a Simulation owned elsewhere (the viewer's Document); `sim` must outlive the source.
// `title` names it (RenderSource::scenePath).
RenderSource renderSourceFor(gp::Simulation& sim, const std::string& title);
// Everything drawn at `frame` (0 <= frame < frameCount), with the cameras it offers: the scene's
// named cameras and each actor's pose for follow:/face: cameras.
render::DemoFrame buildRenderScene(const RenderSource& source, int frame);
// "WxH" -> pixels, each 16..8192; throws gp::Error.
glm::ivec2 parseSize(const std::string& spec);

}  // namespace gp::cli
#endif
