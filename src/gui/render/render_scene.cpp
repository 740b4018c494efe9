#include "gui/render/render_scene.h"

#include <cmath>
#include <algorithm>
#include <glm/gtc/constants.hpp>

#include "comms/error.h"

namespace gp::render {

namespace {
const char* const kOverlayNames[] = {"other", "gaze", "periphery", "aware", "path", "footfalls", "collisions", "contacts"};
static_assert(sizeof(kOverlayNames) / sizeof(kOverlayNames[0]) == size_t(Overlay::Count));
}  // namespace

const char* overlayName(Overlay o) { return o < Overlay::Count ? kOverlayNames[unsigned(o)] : "?"; }

uint32_t parseOverlays(const std::string& list) {
  if (list == "all") return kAllOverlays;
  if (list == "none" || list.empty()) return 0;
  uint32_t mask = 0;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string word = list.substr(start, comma - start);
    bool found = false;
    for (unsigned i = 0; i < unsigned(Overlay::Count); ++i)
      if (word == kOverlayNames[i]) {
        mask |= 1u << i;
        found = true;
      }
    if (!found) {
      std::string known = "all, none";
      for (const char* n : kOverlayNames) known += std::string(", ") + n;
      throw Error("--overlays: unknown overlay '" + word + "'; known: " + known);
    }
    start = comma + 1;
  }
  return mask;
}

void addPolyline(std::vector<Line>& out, const std::vector<glm::vec3>& p, glm::vec3 colour, Overlay kind, bool onTop) {
  for (size_t i = 1; i < p.size(); ++i) out.push_back({p[i - 1], p[i], colour, onTop, kind});
}

void addCross(std::vector<Line>& out, glm::vec3 c, float h, glm::vec3 colour, Overlay kind, bool onTop) {
  out.push_back({c - glm::vec3(h, 0, 0), c + glm::vec3(h, 0, 0), colour, onTop, kind});
  out.push_back({c - glm::vec3(0, h, 0), c + glm::vec3(0, h, 0), colour, onTop, kind});
  out.push_back({c - glm::vec3(0, 0, h), c + glm::vec3(0, 0, h), colour, onTop, kind});
}

void addCircle(std::vector<Line>& out, glm::vec3 c, float r, glm::vec3 colour, Overlay kind, int segments, bool onTop) {
  std::vector<glm::vec3> p;
  for (int i = 0; i <= segments; ++i) {
    const float t = glm::two_pi<float>() * float(i) / float(segments);
    p.push_back(c + glm::vec3(std::sin(t) * r, 0, std::cos(t) * r));
  }
  addPolyline(out, p, colour, kind, onTop);
}

}  // namespace gp::render
