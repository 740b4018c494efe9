#include "gui/render/headless_renderer.h"

// glcorearb.h (through renderer.h) must come before OSMesa's GL/gl.h, which would otherwise
// hide the PFN typedefs of GL 1.x functions. Only this file sees OSMesa; GL calls go through
// the table.
#include "gui/render/renderer.h"
// clang-format off
#include <GL/osmesa.h>
// clang-format on

#include <cstring>

#include "comms/error.h"

namespace gp::render {

namespace {
void* osmesaLoader(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
}  // namespace

struct HeadlessRenderer::Impl {
  int w = 0, h = 0, samples = 0;
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> buffer;  // OSMesa's colour buffer, bottom row first
  std::unique_ptr<Renderer> renderer;
  GLuint fbo = 0, colourRb = 0, depthRb = 0;

  void makeCurrent() {
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw Error("headless renderer: OSMesaMakeCurrent failed");
  }
};

HeadlessRenderer::HeadlessRenderer(int width, int height, int samples) : impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    throw Error("headless renderer: size " + std::to_string(width) + "x" + std::to_string(height) +
                " is outside 1..8192 pixels");
  auto& m = *impl_;
  m.w = width;
  m.h = height;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!m.ctx) throw Error("headless renderer: OSMesa cannot create an OpenGL 3.3 core context");
  m.buffer.assign(size_t(width) * size_t(height) * 4, 0);
  try {
    m.makeCurrent();
    m.renderer = std::make_unique<Renderer>(&osmesaLoader);
    const Gl& gl = m.renderer->gl();
    if (samples >= 2) {
      // Render into a multisampled framebuffer and resolve into OSMesa's buffer: smoother edges
      // for video at no cost in correctness (regions keep their colours).
      gl.GenFramebuffers(1, &m.fbo);
      gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
      gl.GenRenderbuffers(1, &m.colourRb);
      gl.BindRenderbuffer(GL_RENDERBUFFER, m.colourRb);
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.colourRb);
      gl.GenRenderbuffers(1, &m.depthRb);
      gl.BindRenderbuffer(GL_RENDERBUFFER, m.depthRb);
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width, height);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, m.depthRb);
      const bool complete = gl.CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
      gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
      gl.GetError();  // a refused sample count leaves an error flag; the fallback clears it
      if (complete) {
        m.samples = samples;
      } else {
        gl.DeleteFramebuffers(1, &m.fbo);
        gl.DeleteRenderbuffers(1, &m.colourRb);
        gl.DeleteRenderbuffers(1, &m.depthRb);
        m.fbo = m.colourRb = m.depthRb = 0;
      }
    }
  } catch (...) {
    m.renderer.reset();
    OSMesaDestroyContext(m.ctx);
    throw;
  }
}

HeadlessRenderer::~HeadlessRenderer() {
  auto& m = *impl_;
  m.makeCurrent();
  if (m.fbo) {
    const Gl& gl = m.renderer->gl();
    gl.DeleteFramebuffers(1, &m.fbo);
    gl.DeleteRenderbuffers(1, &m.colourRb);
    gl.DeleteRenderbuffers(1, &m.depthRb);
  }
  m.renderer.reset();
  OSMesaDestroyContext(m.ctx);
}

Image HeadlessRenderer::render(const RenderScene& scene) {
  auto& m = *impl_;
  m.makeCurrent();
  const Gl& gl = m.renderer->gl();
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  m.renderer->draw(scene, m.w, m.h);
  if (m.fbo) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl.BlitFramebuffer(0, 0, m.w, m.h, 0, 0, m.w, m.h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  gl.Finish();
  gl.check("HeadlessRenderer::render");
  Image im;
  im.width = m.w;
  im.height = m.h;
  im.rgba.resize(m.buffer.size());
  const size_t row = size_t(m.w) * 4;
  for (int y = 0; y < m.h; ++y)
    std::memcpy(im.rgba.data() + size_t(y) * row, m.buffer.data() + size_t(m.h - 1 - y) * row, row);
  return im;
}

int HeadlessRenderer::width() const { return impl_->w; }
int HeadlessRenderer::height() const { return impl_->h; }
int HeadlessRenderer::samples() const { return impl_->samples; }
Renderer& HeadlessRenderer::renderer() { return *impl_->renderer; }

}  // namespace gp::render
