#pragma once
// One table of OpenGL 3.3 core function pointers, filled from whichever context is current
// (glfwGetProcAddress for a window, OSMesaGetProcAddress headless). Calling GL through this
// table instead of the gl* symbols avoids the libGL/libOSMesa symbol clash described in
// docs/rendering.md, so one binary can hold both a window and a headless mode.
#include <GL/glcorearb.h>

#include <string>

namespace gp::render {

// Returns the address of a GL entry point by name, or null. Matches both GLFW's and OSMesa's
// getters once cast.
using GlProcLoader = void* (*)(const char* name);

// X-macro list: (name without the gl prefix, PFN type).
#define GP_GL_FUNCTIONS(X)                                          \
  X(ActiveTexture, PFNGLACTIVETEXTUREPROC)                          \
  X(AttachShader, PFNGLATTACHSHADERPROC)                            \
  X(BindBuffer, PFNGLBINDBUFFERPROC)                                \
  X(BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                      \
  X(BindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)                    \
  X(BindVertexArray, PFNGLBINDVERTEXARRAYPROC)                      \
  X(BlendFunc, PFNGLBLENDFUNCPROC)                                  \
  X(BlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC)                      \
  X(BufferData, PFNGLBUFFERDATAPROC)                                \
  X(CheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)        \
  X(Clear, PFNGLCLEARPROC)                                          \
  X(ClearColor, PFNGLCLEARCOLORPROC)                                \
  X(CompileShader, PFNGLCOMPILESHADERPROC)                          \
  X(CreateProgram, PFNGLCREATEPROGRAMPROC)                          \
  X(CreateShader, PFNGLCREATESHADERPROC)                            \
  X(CullFace, PFNGLCULLFACEPROC)                                    \
  X(DeleteBuffers, PFNGLDELETEBUFFERSPROC)                          \
  X(DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)                \
  X(DeleteProgram, PFNGLDELETEPROGRAMPROC)                          \
  X(DeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)              \
  X(DeleteShader, PFNGLDELETESHADERPROC)                            \
  X(DeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)                \
  X(DepthFunc, PFNGLDEPTHFUNCPROC)                                  \
  X(DepthMask, PFNGLDEPTHMASKPROC)                                  \
  X(Disable, PFNGLDISABLEPROC)                                      \
  X(DrawArrays, PFNGLDRAWARRAYSPROC)                                \
  X(DrawElements, PFNGLDRAWELEMENTSPROC)                            \
  X(Enable, PFNGLENABLEPROC)                                        \
  X(EnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC)      \
  X(Finish, PFNGLFINISHPROC)                                        \
  X(FramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)      \
  X(GenBuffers, PFNGLGENBUFFERSPROC)                                \
  X(GenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                      \
  X(GenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)                    \
  X(GenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                      \
  X(GetError, PFNGLGETERRORPROC)                                    \
  X(GetIntegerv, PFNGLGETINTEGERVPROC)                              \
  X(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)                  \
  X(GetProgramiv, PFNGLGETPROGRAMIVPROC)                            \
  X(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)                    \
  X(GetShaderiv, PFNGLGETSHADERIVPROC)                              \
  X(GetString, PFNGLGETSTRINGPROC)                                  \
  X(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)                \
  X(LinkProgram, PFNGLLINKPROGRAMPROC)                              \
  X(PixelStorei, PFNGLPIXELSTOREIPROC)                              \
  X(PolygonOffset, PFNGLPOLYGONOFFSETPROC)                          \
  X(ReadBuffer, PFNGLREADBUFFERPROC)                                \
  X(ReadPixels, PFNGLREADPIXELSPROC)                                \
  X(RenderbufferStorageMultisample, PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC) \
  X(ShaderSource, PFNGLSHADERSOURCEPROC)                            \
  X(Uniform1f, PFNGLUNIFORM1FPROC)                                  \
  X(Uniform1i, PFNGLUNIFORM1IPROC)                                  \
  X(Uniform3fv, PFNGLUNIFORM3FVPROC)                                \
  X(Uniform4fv, PFNGLUNIFORM4FVPROC)                                \
  X(UniformMatrix3fv, PFNGLUNIFORMMATRIX3FVPROC)                    \
  X(UniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)                    \
  X(UseProgram, PFNGLUSEPROGRAMPROC)                                \
  X(VertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)              \
  X(Viewport, PFNGLVIEWPORTPROC)

// Call as gl.Clear(GL_COLOR_BUFFER_BIT). Valid only while the context it was loaded from is
// current (or one of the same driver and version).
struct Gl {
#define GP_GL_MEMBER(name, type) type name = nullptr;
  GP_GL_FUNCTIONS(GP_GL_MEMBER)
#undef GP_GL_MEMBER

  // Fills every pointer; throws gp::Error naming the first missing function, or if the
  // context is older than 3.3.
  void load(GlProcLoader loader);
  // "4.5 (Core Profile) Mesa 22.3.6"-style strings of the current context.
  std::string version() const;
  std::string renderer() const;
  // Throws gp::Error with `where` and the GL error code if the error flag is set.
  void check(const char* where) const;
};

}  // namespace gp::render
