#pragma once
// What the renderer draws in one frame: plain data, filled by whoever owns the world (the
// scene, the mannequins, the overlays). The renderer keeps no state about it between frames
// except the GPU copies of meshes it has already seen.
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "gui/render/camera.h"
#include "gui/render/mesh.h"

namespace gp::render {

// One mesh placed in the world.
struct DrawItem {
  MeshPtr mesh;                       // required; shared between items and frames
  glm::mat4 model{1.0f};              // mesh frame -> world (metres), rigid or scaled
  glm::vec3 colour{0.7f, 0.7f, 0.7f};  // RGB in [0,1], as displayed
  bool highlighted = false;           // drawn brighter (selection, aware list)
  uint32_t pickId = 0;                // returned by the Picker; 0 = not pickable
};

// A line segment overlay (gaze ray, path piece, footfall cross). Drawn 1 pixel wide.
struct Line {
  glm::vec3 a{0.0f}, b{0.0f};  // metres
  glm::vec3 colour{1.0f, 1.0f, 0.0f};
  bool onTop = false;  // ignore depth: visible through the objects in front
};

struct RenderScene {
  std::vector<DrawItem> items;
  std::vector<Line> lines;
  Camera camera;
  glm::vec3 background{0.62f, 0.70f, 0.80f};  // RGB in [0,1], as displayed
  bool grid = true;          // ground grid on y = 0
  float gridExtent = 20.0f;  // metres either side of the origin
  float gridSpacing = 1.0f;  // metres between lines; every 5th line is darker
  // Light: a direction towards the light (normalised on use) and its share of the colour.
  glm::vec3 lightDirection{0.4f, 1.0f, 0.3f};
  float ambient = 0.35f;  // [0,1]
};

// Line helpers, appending to `out`.
void addPolyline(std::vector<Line>& out, const std::vector<glm::vec3>& points, glm::vec3 colour, bool onTop = false);
void addCross(std::vector<Line>& out, glm::vec3 centre, float halfSize, glm::vec3 colour, bool onTop = false);
// A circle in the horizontal plane through `centre`, radius metres.
void addCircle(std::vector<Line>& out, glm::vec3 centre, float radius, glm::vec3 colour, int segments = 32,
               bool onTop = false);

}  // namespace gp::render
