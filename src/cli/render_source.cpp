#include "cli/render_source.h"
#ifdef GEPPETTO_HAVE_GUI

#include "comms/error.h"

namespace gp::cli {

RenderSource openRenderSource(const std::string& scenePath) {
  RenderSource s;
  s.scenePath = scenePath;
  if (!scenePath.empty())
    throw Error(scenePath +
                ": drawing scene files is not connected yet (the World -> RenderScene step in "
                "src/cli/render_source.cpp); run without a scene for the built-in demo");
  return s;
}

render::DemoFrame buildRenderScene(const RenderSource&, int frame) { return render::demoFrame(frame); }

glm::ivec2 parseSize(const std::string& spec) {
  const size_t x = spec.find('x');
  auto num = [&](const std::string& t) {
    size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(t, &used);
    } catch (...) {
      used = 0;
    }
    if (t.empty() || used != t.size()) throw Error("--size: '" + spec + "' is not WxH (e.g. 640x360)");
    return v;
  };
  if (x == std::string::npos) throw Error("--size: '" + spec + "' is not WxH (e.g. 640x360)");
  const glm::ivec2 s(num(spec.substr(0, x)), num(spec.substr(x + 1)));
  if (s.x < 16 || s.y < 16 || s.x > 8192 || s.y > 8192)
    throw Error("--size: " + spec + " is outside 16..8192 pixels per side");
  return s;
}

}  // namespace gp::cli
#endif
