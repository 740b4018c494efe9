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

// What an overlay line shows, so each kind can be switched on and off (RenderScene::overlays).
enum class Overlay : uint8_t {
  Other = 0,   // always drawn unless every overlay is off
  Gaze,        // gaze ray and focus of attention
  Periphery,   // the periphery of vision
  Aware,       // marks on objects in the aware list
  Path,        // path spline
  Footfalls,   // planned footfalls
  Collisions,  // detected collisions
  Contacts,    // a competence's contact positions
  Count
};
constexpr uint32_t overlayBit(Overlay o) { return 1u << unsigned(o); }
constexpr uint32_t kAllOverlays = (1u << unsigned(Overlay::Count)) - 1u;
// "gaze", "periphery", "aware", "path", "footfalls", "collisions", "contacts", "other".
const char* overlayName(Overlay o);
// Parses "all", "none" or a comma-separated list of names into a mask; throws gp::Error naming
// the unknown word and the known ones.
uint32_t parseOverlays(const std::string& list);

// A line segment overlay (gaze ray, path piece, footfall cross). Drawn 1 pixel wide.
struct Line {
  glm::vec3 a{0.0f}, b{0.0f};  // metres
  glm::vec3 colour{1.0f, 1.0f, 0.0f};
  bool onTop = false;  // ignore depth: visible through the objects in front
  Overlay kind = Overlay::Other;
};

struct RenderScene {
  std::vector<DrawItem> items;
  std::vector<Line> lines;
  Camera camera;
  glm::vec3 background{0.62f, 0.70f, 0.80f};  // RGB in [0,1], as displayed
  bool grid = true;          // ground grid on y = 0
  uint32_t overlays = kAllOverlays;  // overlayBit()s of the Line kinds to draw
  float gridExtent = 20.0f;  // metres either side of the origin
  float gridSpacing = 1.0f;  // metres between lines; every 5th line is darker
  // Light: a direction towards the light (normalised on use) and its share of the colour.
  glm::vec3 lightDirection{0.4f, 1.0f, 0.3f};
  float ambient = 0.35f;  // [0,1]
};

// Line helpers, appending to `out`.
void addPolyline(std::vector<Line>& out, const std::vector<glm::vec3>& points, glm::vec3 colour,
                 Overlay kind = Overlay::Other, bool onTop = false);
void addCross(std::vector<Line>& out, glm::vec3 centre, float halfSize, glm::vec3 colour,
              Overlay kind = Overlay::Other, bool onTop = false);
// A circle in the horizontal plane through `centre`, radius metres.
void addCircle(std::vector<Line>& out, glm::vec3 centre, float radius, glm::vec3 colour,
               Overlay kind = Overlay::Other, int segments = 32, bool onTop = false);

}  // namespace gp::render
