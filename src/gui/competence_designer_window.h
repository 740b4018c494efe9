#pragma once
// CompetenceDesignerWindow: the designer's dialog (thesis 5.5, Figures 5.4, 5.6, 5.7, 5.14a) over
// CompetenceDesigner, the library's API - the window holds no competence logic of its own. Load a
// BVH clip and scrub it; name a period at the current time; add a contact argument at a
// place-holder position; add a contact point for an end effector at the current time; set each
// secondary-action parameter per period as minimum, maximum, standard or fixed; save; open.
// Every action is one API call; an error is shown in the window and changes nothing.
//
// In the main view (thesis Figure 5.7): while the window is open with a motion loaded and "Show in
// the main view" is on, the view shows the mannequin playing the clip at the window's time slider,
// in the motion frame (the floor at y = 0, facing +z), with the place-holder as a blue sphere and
// each contact argument as an orange one. Dragging a sphere moves it at its height (the place-holder,
// or the contact: CompetenceDesigner::moveContact). "Try on an object" saves the competence and asks
// the viewer to invoke it on the next object clicked in the scene.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/competence/competence_designer.h"
#include "gui/render/camera_rig.h"
#include "gui/render/render_scene.h"

namespace gp::gui {

class CompetenceDesignerWindow {
 public:
  // layout(name): called after each widget so scripts can find it (the viewer's --log-events);
  // logged(what): each action's result.
  CompetenceDesignerWindow(std::function<void(const std::string&)> layout, std::function<void(const std::string&)> logged);
  bool open = false;
  // Draws the window when open (inside an ImGui frame).
  void draw();
  const CompetenceDesigner& designer() const { return d_; }
  // Once saved: the file written (the viewer makes it the active competence).
  const std::string& savedPath() const { return saved_; }

  // ---- The main view (the viewer calls these; pick ids are the window's own while previewing).
  bool previewing() const { return open && showInView_ && d_.hasMotion(); }
  // The mannequin at the current time, the spheres, the effector's point; a camera named "designer".
  void buildPreview(render::RenderScene& scene, render::CameraTargets& cameras);
  // Bumped whenever what the preview shows moves (for scripts re-reading the spheres' places).
  uint64_t viewRevision() const { return viewRevision_; }
  // A camera looking at the mannequin from its front, once, when the preview first shows a motion.
  std::optional<render::Camera> takeCameraRequest();
  bool isSphere(uint32_t pickId) const;
  std::optional<glm::vec3> spherePosition(uint32_t pickId) const;  // m, motion frame
  void dragSphere(uint32_t pickId, glm::vec3 position);            // m, motion frame
  void dragSphereEnd(uint32_t pickId);
  // "Try on an object" was pressed: the file the competence was saved to (once), else "".
  std::string takeTryRequest();
  static constexpr uint32_t kPlaceholderPick = 1;  // contact i is kPlaceholderPick + 1 + i

 private:
  template <class F>
  void act(const std::string& what, F&& f);
  CompetenceDesigner d_;
  std::function<void(const std::string&)> layout_, logged_;
  std::string status_, saved_;
  char motion_[512] = "motions/drink.bvh";
  char file_[512] = "";  // the competence file to save or open
  char period_[64] = "reach";
  char contact_[64] = "can";
  float time_ = 0;          // s of motion: the designer's current time
  float placeholder_[3] = {0.3f, 0.9f, 0.4f};  // m, motion frame
  int effector_ = 0;        // EndEffector index
  int paramPeriod_ = 0;
  bool showInView_ = true;
  bool cameraAsked_ = false;     // the designer camera was handed to the viewer
  uint64_t viewRevision_ = 0;
  std::string tryFile_;          // set by "Try on an object", taken by the viewer
  // The clip drawn in the view: the adapter (for its motion frame) remade when the competence changes.
  std::unique_ptr<MotionAdapter> adapter_;
  Competence adapterFor_;
  std::vector<std::pair<render::MeshPtr, int>> body_;  // mesh, joint
  std::vector<glm::vec3> bodyColours_;
  render::MeshPtr sphere_;
  glm::vec3 dragStartPos_{0.0f};
};

}  // namespace gp::gui
