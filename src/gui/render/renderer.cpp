#include "gui/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <string>

#include "comms/error.h"

namespace gp::render {

namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
uniform mat4 uViewProj;
uniform mat4 uModel;
uniform mat3 uNormalMatrix;
out vec3 vNormal;
void main() {
  vNormal = uNormalMatrix * aNormal;
  gl_Position = uViewProj * uModel * vec4(aPos, 1.0);
}
)";

// Directional light plus ambient; a faint sky/ground fill keeps faces turned away from the
// light readable. Back faces are lit as seen, so open meshes do not turn black.
const char* kMeshFs = R"(#version 330 core
in vec3 vNormal;
uniform vec3 uColour;
uniform vec3 uLightDir;
uniform float uAmbient;
uniform float uHighlight;
out vec4 fragColour;
void main() {
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  float diffuse = max(dot(n, uLightDir), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float light = uAmbient * (0.75 + 0.25 * sky) + (1.0 - uAmbient) * diffuse;
  vec3 c = uColour * light;
  c = mix(c, vec3(1.0, 0.95, 0.6), 0.35 * uHighlight);
  fragColour = vec4(c, 1.0);
}
)";

const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aColour;
uniform mat4 uViewProj;
out vec3 vColour;
void main() {
  vColour = aColour;
  gl_Position = uViewProj * vec4(aPos, 1.0);
}
)";

const char* kLineFs = R"(#version 330 core
in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }
)";

GLuint compile(const Gl& gl, GLenum type, const char* src, const char* what) {
  const GLuint s = gl.CreateShader(type);
  gl.ShaderSource(s, 1, &src, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    gl.DeleteShader(s);
    throw Error(std::string("renderer: shader '") + what + "' does not compile: " + log);
  }
  return s;
}

GLuint link(const Gl& gl, const char* vs, const char* fs, const char* what) {
  const GLuint v = compile(gl, GL_VERTEX_SHADER, vs, what);
  const GLuint f = compile(gl, GL_FRAGMENT_SHADER, fs, what);
  const GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    gl.DeleteProgram(p);
    throw Error(std::string("renderer: program '") + what + "' does not link: " + log);
  }
  return p;
}

void pushVertex(std::vector<float>& v, glm::vec3 p, glm::vec3 c) {
  v.insert(v.end(), {p.x, p.y, p.z, c.x, c.y, c.z});
}

}  // namespace

Renderer::Renderer(GlProcLoader loader) {
  gl_.load(loader);
  meshProgram_ = link(gl_, kMeshVs, kMeshFs, "mesh");
  lineProgram_ = link(gl_, kLineVs, kLineFs, "line");
  mu_.viewProj = gl_.GetUniformLocation(meshProgram_, "uViewProj");
  mu_.model = gl_.GetUniformLocation(meshProgram_, "uModel");
  mu_.normalMatrix = gl_.GetUniformLocation(meshProgram_, "uNormalMatrix");
  mu_.colour = gl_.GetUniformLocation(meshProgram_, "uColour");
  mu_.lightDir = gl_.GetUniformLocation(meshProgram_, "uLightDir");
  mu_.ambient = gl_.GetUniformLocation(meshProgram_, "uAmbient");
  mu_.highlight = gl_.GetUniformLocation(meshProgram_, "uHighlight");
  lu_.viewProj = gl_.GetUniformLocation(lineProgram_, "uViewProj");

  gl_.GenVertexArrays(1, &lineVao_);
  gl_.GenBuffers(1, &lineVbo_);
  gl_.BindVertexArray(lineVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  gl_.BindVertexArray(0);
  gl_.check("Renderer setup");
}

Renderer::~Renderer() {
  for (auto& [id, m] : meshes_) {
    gl_.DeleteVertexArrays(1, &m.vao);
    gl_.DeleteBuffers(1, &m.vbo);
    gl_.DeleteBuffers(1, &m.ibo);
  }
  gl_.DeleteVertexArrays(1, &lineVao_);
  gl_.DeleteBuffers(1, &lineVbo_);
  gl_.DeleteProgram(meshProgram_);
  gl_.DeleteProgram(lineProgram_);
}

const Renderer::GpuMesh& Renderer::upload(const MeshPtr& mesh) {
  auto it = meshes_.find(mesh->id());
  if (it != meshes_.end()) return it->second;
  const MeshData& d = mesh->data();
  GpuMesh g;
  g.source = mesh;
  g.indexCount = GLsizei(d.indices.size());
  // Interleaved position + normal.
  std::vector<float> v;
  v.reserve(d.positions.size() * 6);
  for (size_t i = 0; i < d.positions.size(); ++i) pushVertex(v, d.positions[i], d.normals[i]);
  gl_.GenVertexArrays(1, &g.vao);
  gl_.GenBuffers(1, &g.vbo);
  gl_.GenBuffers(1, &g.ibo);
  gl_.BindVertexArray(g.vao);
  gl_.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(d.indices.size() * sizeof(uint32_t)), d.indices.data(),
                 GL_STATIC_DRAW);
  gl_.EnableVertexAttribArray(0);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl_.EnableVertexAttribArray(1);
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  gl_.BindVertexArray(0);
  return meshes_.emplace(mesh->id(), g).first->second;
}

void Renderer::releaseExpired() {
  for (auto it = meshes_.begin(); it != meshes_.end();) {
    if (it->second.source.expired()) {
      gl_.DeleteVertexArrays(1, &it->second.vao);
      gl_.DeleteBuffers(1, &it->second.vbo);
      gl_.DeleteBuffers(1, &it->second.ibo);
      it = meshes_.erase(it);
    } else {
      ++it;
    }
  }
}

void Renderer::drawLines(const std::vector<float>& v, const glm::mat4& viewProj, bool depthTest) {
  if (v.empty()) return;
  if (depthTest)
    gl_.Enable(GL_DEPTH_TEST);
  else
    gl_.Disable(GL_DEPTH_TEST);
  gl_.UseProgram(lineProgram_);
  gl_.UniformMatrix4fv(lu_.viewProj, 1, GL_FALSE, glm::value_ptr(viewProj));
  gl_.BindVertexArray(lineVao_);
  gl_.BindBuffer(GL_ARRAY_BUFFER, lineVbo_);
  gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
  gl_.DrawArrays(GL_LINES, 0, GLsizei(v.size() / 6));
  gl_.BindVertexArray(0);
}

void Renderer::draw(const RenderScene& s, int w, int h, int x0, int y0) {
  releaseExpired();
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(x0, y0, w, h);
  gl_.ClearColor(s.background.r, s.background.g, s.background.b, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.Disable(GL_CULL_FACE);
  gl_.Disable(GL_BLEND);
  const glm::mat4 viewProj = projectionMatrix(s.camera, float(w) / float(std::max(1, h))) * viewMatrix(s.camera);

  if (s.grid && s.gridSpacing > 0.0f && s.gridExtent > 0.0f) {
    // Lines fade into the background towards the edge so the grid has no hard border.
    scratch_.clear();
    const int n = std::min(2000, int(std::floor(s.gridExtent / s.gridSpacing)));
    const float e = float(n) * s.gridSpacing;
    const glm::vec3 minor = glm::mix(s.background, glm::vec3(0.35f), 0.45f);
    const glm::vec3 major = glm::mix(s.background, glm::vec3(0.15f), 0.6f);
    for (int i = -n; i <= n; ++i) {
      const float t = float(i) * s.gridSpacing;
      const glm::vec3 c = (i % 5 == 0) ? major : minor;
      // Lines far from the centre are fainter; each line keeps its colour to 60% of the extent
      // and fades to the background at the end.
      const glm::vec3 cc = glm::mix(c, s.background, std::clamp((std::abs(t) / e - 0.6f) / 0.4f, 0.0f, 1.0f));
      for (int half = -1; half <= 1; half += 2) {
        const float m = float(half) * 0.6f * e, end = float(half) * e;
        pushVertex(scratch_, {t, 0, 0}, cc);
        pushVertex(scratch_, {t, 0, m}, cc);
        pushVertex(scratch_, {t, 0, m}, cc);
        pushVertex(scratch_, {t, 0, end}, s.background);
        pushVertex(scratch_, {0, 0, t}, cc);
        pushVertex(scratch_, {m, 0, t}, cc);
        pushVertex(scratch_, {m, 0, t}, cc);
        pushVertex(scratch_, {end, 0, t}, s.background);
      }
    }
    drawLines(scratch_, viewProj, true);
  }

  gl_.UseProgram(meshProgram_);
  gl_.UniformMatrix4fv(mu_.viewProj, 1, GL_FALSE, glm::value_ptr(viewProj));
  const glm::vec3 light = glm::length(s.lightDirection) > 1e-6f ? glm::normalize(s.lightDirection) : glm::vec3(0, 1, 0);
  gl_.Uniform3fv(mu_.lightDir, 1, glm::value_ptr(light));
  gl_.Uniform1f(mu_.ambient, std::clamp(s.ambient, 0.0f, 1.0f));
  for (const DrawItem& item : s.items) {
    if (!item.mesh || item.mesh->triangleCount() == 0) continue;
    const GpuMesh& g = upload(item.mesh);
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(item.model)));
    gl_.UseProgram(meshProgram_);
    gl_.UniformMatrix4fv(mu_.model, 1, GL_FALSE, glm::value_ptr(item.model));
    gl_.UniformMatrix3fv(mu_.normalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
    gl_.Uniform3fv(mu_.colour, 1, glm::value_ptr(item.colour));
    gl_.Uniform1f(mu_.highlight, item.highlighted ? 1.0f : 0.0f);
    gl_.BindVertexArray(g.vao);
    gl_.DrawElements(GL_TRIANGLES, g.indexCount, GL_UNSIGNED_INT, nullptr);
  }
  gl_.BindVertexArray(0);

  for (int pass = 0; pass < 2; ++pass) {
    const bool onTop = pass == 1;
    scratch_.clear();
    for (const Line& l : s.lines)
      if (l.onTop == onTop && (s.overlays & overlayBit(l.kind))) {
        pushVertex(scratch_, l.a, l.colour);
        pushVertex(scratch_, l.b, l.colour);
      }
    drawLines(scratch_, viewProj, !onTop);
  }
  gl_.Enable(GL_DEPTH_TEST);
  gl_.UseProgram(0);
  gl_.check("Renderer::draw");
}

}  // namespace gp::render
