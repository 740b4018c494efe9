#pragma once
// Renders RenderScenes without a display or GPU: an OSMesa (llvmpipe) OpenGL 3.3 core context
// with its own colour buffer, the same Renderer the window uses, and optional multisampling.
#include <memory>

#include "gui/render/image.h"
#include "gui/render/render_scene.h"

namespace gp::render {

class Renderer;

class HeadlessRenderer {
 public:
  // width, height: pixels, 1..8192. samples: multisample anti-aliasing, 0 (off) or 2..8; if the
  // driver refuses, it falls back to 0. Throws gp::Error if no OSMesa context can be created.
  HeadlessRenderer(int width, int height, int samples = 4);
  ~HeadlessRenderer();
  HeadlessRenderer(const HeadlessRenderer&) = delete;
  HeadlessRenderer& operator=(const HeadlessRenderer&) = delete;

  // Draws the scene and returns the picture, top row first.
  Image render(const RenderScene& scene);
  int width() const;
  int height() const;
  int samples() const;  // in effect
  // Access to the renderer (for its mesh cache and GL strings).
  Renderer& renderer();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gp::render
