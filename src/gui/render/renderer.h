#pragma once
// Draws a RenderScene with OpenGL 3.3 core into the framebuffer that is bound when draw() is
// called: a GLFW window's back buffer or the headless context's buffer. Knows no window system;
// it is given a function loader for the current context.
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "gui/render/gl_api.h"
#include "gui/render/render_scene.h"

namespace gp::render {

class Renderer {
 public:
  // Loads GL through `loader` and builds the shaders; the context must be current and must stay
  // current (or be made current again) whenever this object is used or destroyed.
  explicit Renderer(GlProcLoader loader);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Clears the bound framebuffer to the background and draws grid, items and lines into the
  // viewport of widthPx x heightPx pixels whose bottom-left corner is at (x0Px, y0Px) (GL's
  // convention: y up from the bottom of the framebuffer).
  void draw(const RenderScene& scene, int widthPx, int heightPx, int x0Px = 0, int y0Px = 0);

  const Gl& gl() const { return gl_; }
  // Meshes currently held on the GPU (freed once no MeshPtr to them is left).
  size_t cachedMeshCount() const { return meshes_.size(); }

 private:
  struct GpuMesh {
    std::weak_ptr<const Mesh> source;
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei indexCount = 0;
  };
  const GpuMesh& upload(const MeshPtr& mesh);
  void releaseExpired();
  void drawLines(const std::vector<float>& vertices, const glm::mat4& viewProj, bool depthTest);

  Gl gl_;
  GLuint meshProgram_ = 0, lineProgram_ = 0;
  GLuint lineVao_ = 0, lineVbo_ = 0;
  struct {
    GLint viewProj, model, normalMatrix, colour, lightDir, ambient, highlight;
  } mu_{};
  struct {
    GLint viewProj;
  } lu_{};
  std::unordered_map<uint64_t, GpuMesh> meshes_;
  std::vector<float> scratch_;
};

}  // namespace gp::render
