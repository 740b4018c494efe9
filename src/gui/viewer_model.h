#pragma once
// What the viewer shows and whom it tells about clicks: the lead implements this over the
// simulation (world, mannequins, frame cache); the viewer itself holds no behaviour. Every call
// is made on the UI thread, once per UI frame at most.
#include <optional>
#include <string>

#include "gui/render/camera_rig.h"
#include "gui/render/picker.h"
#include "gui/render/render_scene.h"

namespace gp::gui {

class ViewerModel {
 public:
  virtual ~ViewerModel() = default;
  virtual std::string title() const = 0;   // window title and menu label
  virtual int frameCount() const = 0;      // scene length, frames, >= 1
  virtual double framesPerSecond() const = 0;
  // Frames [0, n) that can be shown without computing (drawn on the timeline bar; playback
  // waits at n). Default: all.
  virtual int framesReady() const { return frameCount(); }
  // Background work for about `budgetSeconds` of this UI frame (compute stale frames in slices,
  // or poll a worker thread). `currentFrame` is the frame being looked at.
  virtual void update(int currentFrame, double budgetSeconds) {
    (void)currentFrame;
    (void)budgetSeconds;
  }
  // What to draw at `frame`: items, lines, background, grid; the camera is set by the viewer.
  // `cameras`: the scene's named cameras and the actors' poses (follow:/face: cameras).
  virtual void buildFrame(int frame, render::RenderScene& scene, render::CameraTargets& cameras) = 0;
  // Extra menus inside the main menu bar (ImGui::BeginMenu...), and extra windows/popups.
  virtual void drawMenus() {}
  virtual void drawWindows(int currentFrame) { (void)currentFrame; }
  // A click in the 3D view (button 0 left, 1 right): the item hit, if any, and the ground point
  // (y = 0) under the cursor, if it is on the ground.
  virtual void onClick(int frame, int button, const std::optional<render::PickHit>& hit,
                       const std::optional<glm::vec3>& ground) {
    (void)frame, (void)button, (void)hit, (void)ground;
  }
  // A left drag that starts on the selected item moves it instead of orbiting if dragStart
  // returns true; dragTo then gets the ground point (y = 0) under the cursor whenever it moves,
  // and dragEnd comes once at the release.
  virtual bool dragStart(int frame, const render::PickHit& hit) {
    (void)frame, (void)hit;
    return false;
  }
  virtual void dragTo(int frame, const glm::vec3& ground) { (void)frame, (void)ground; }
  virtual void dragEnd(int frame) { (void)frame; }
  // A handle the model moves without it being selected first (a left press on it starts a drag).
  virtual bool draggable(uint32_t pickId) const {
    (void)pickId;
    return false;
  }
  // The height (m) of the horizontal plane dragTo's point is on while a drag is in progress (0:
  // the ground; a handle in the air is dragged at its own height).
  virtual float dragHeight() const { return 0.0f; }
  // A camera the view should move to, taken once (the mouse orbits on from there).
  virtual std::optional<render::Camera> takeCameraRequest() { return std::nullopt; }
  // Changes when pickable items move other than by playback: with --log-events the viewer then
  // logs the "layout: pick" lines again (scripts take the latest).
  virtual uint64_t pickLayoutRevision() const { return 0; }
  // The window is closing (normally: a crash never gets here, which is what autosave is for).
  virtual void closing() {}
};

}  // namespace gp::gui
