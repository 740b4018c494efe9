#include "gui/render/gl_api.h"

#include <cstdio>

#include "comms/error.h"

namespace gp::render {

void Gl::load(GlProcLoader loader) {
  if (!loader) throw Error("OpenGL: no function loader given");
#define GP_GL_LOAD(name, type)                                             \
  name = reinterpret_cast<type>(loader("gl" #name));                       \
  if (!name) throw Error("OpenGL: the context has no function gl" #name " (need 3.3 core)");
  GP_GL_FUNCTIONS(GP_GL_LOAD)
#undef GP_GL_LOAD
  GLint major = 0, minor = 0;
  GetIntegerv(GL_MAJOR_VERSION, &major);
  GetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33)
    throw Error("OpenGL: need version 3.3, the context is " + std::to_string(major) + "." + std::to_string(minor));
}

std::string Gl::version() const {
  const auto* s = reinterpret_cast<const char*>(GetString(GL_VERSION));
  return s ? s : "";
}

std::string Gl::renderer() const {
  const auto* s = reinterpret_cast<const char*>(GetString(GL_RENDERER));
  return s ? s : "";
}

void Gl::check(const char* where) const {
  const GLenum e = GetError();
  if (e != GL_NO_ERROR) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04x", e);
    throw Error(std::string("OpenGL error ") + buf + " in " + where);
  }
}

}  // namespace gp::render
