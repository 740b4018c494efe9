#include "gui/render/render_scene.h"

#include <cmath>
#include <glm/gtc/constants.hpp>

namespace gp::render {

void addPolyline(std::vector<Line>& out, const std::vector<glm::vec3>& p, glm::vec3 colour, bool onTop) {
  for (size_t i = 1; i < p.size(); ++i) out.push_back({p[i - 1], p[i], colour, onTop});
}

void addCross(std::vector<Line>& out, glm::vec3 c, float h, glm::vec3 colour, bool onTop) {
  out.push_back({c - glm::vec3(h, 0, 0), c + glm::vec3(h, 0, 0), colour, onTop});
  out.push_back({c - glm::vec3(0, h, 0), c + glm::vec3(0, h, 0), colour, onTop});
  out.push_back({c - glm::vec3(0, 0, h), c + glm::vec3(0, 0, h), colour, onTop});
}

void addCircle(std::vector<Line>& out, glm::vec3 c, float r, glm::vec3 colour, int segments, bool onTop) {
  std::vector<glm::vec3> p;
  for (int i = 0; i <= segments; ++i) {
    const float t = glm::two_pi<float>() * float(i) / float(segments);
    p.push_back(c + glm::vec3(std::sin(t) * r, 0, std::cos(t) * r));
  }
  addPolyline(out, p, colour, onTop);
}

}  // namespace gp::render
