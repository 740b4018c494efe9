#pragma once
// SceneViewerModel: the viewer's window onto a Document (gp::Document, the library's editing
// API). It holds no behaviour: frames are computed by Document::computeSlice within the UI
// frame's budget; a click on an object opens its menu (features as sliders, flags, what the
// selected actor can do with it); a click on an actor selects it and opens its menu (attention
// and walking parameters, one slider per comm ranged by its CommInfo; destinations); a left drag
// on the selected object moves it on the ground at the current frame (a key); Ctrl+Z / Ctrl+Y undo
// and redo; Ctrl+S saves. Every one of these is one Document call.
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <mutex>
#include <string>

#include "agents/scene/background_compute.h"
#include "agents/scene/document.h"
#include "gui/competence_designer_window.h"
#include "gui/invoke_dialog.h"
#include "gui/viewer_model.h"

namespace gp::gui {

// Draws a Simulation's frame (the renderer's seam, supplied by the caller so that the viewer and
// `geppetto render` share one drawing code).
using FrameDrawer = std::function<void(int frame, render::RenderScene&, render::CameraTargets&)>;
using DrawerFactory = std::function<FrameDrawer(Simulation&)>;

class SceneViewerModel : public ViewerModel {
 public:
  // logEvents: print the menus' widget rectangles and every edit on stdout (for scripts).
  // Autosave: every `autosaveSeconds` (> 0; 0 turns it off) of wall time a dirty document is
  // copied to its recovery file (Document::autosave). If a recovery file exists when the model
  // is made (the last session died with unsaved work), the window first asks whether to restore it.
  // threaded: stale frames are computed on a worker (BackgroundCompute) and drawn from what it
  // hands over, so the UI thread never waits for a frame's simulation; false: computed in slices
  // of the UI frame's budget on the UI thread (Document::computeSlice).
  SceneViewerModel(Document& doc, DrawerFactory drawers, bool logEvents = false, double autosaveSeconds = 60,
                   bool threaded = true);
  ~SceneViewerModel() override;

  std::string title() const override;
  int frameCount() const override { return doc_.scene().frames; }
  double framesPerSecond() const override { return doc_.scene().fps; }
  int framesReady() const override { return bg_ ? bg_->framesReady() : doc_.framesReady(); }
  void update(int currentFrame, double budgetSeconds) override;
  void buildFrame(int frame, render::RenderScene& scene, render::CameraTargets& cameras) override;
  void drawMenus() override;
  void drawWindows(int currentFrame) override;
  void onClick(int frame, int button, const std::optional<render::PickHit>& hit,
               const std::optional<glm::vec3>& ground) override;
  bool dragStart(int frame, const render::PickHit& hit) override;
  void dragTo(int frame, const glm::vec3& ground) override;
  void dragEnd(int frame) override;
  // The competence designer's spheres in the main view (CompetenceDesignerWindow::buildPreview).
  bool draggable(uint32_t pickId) const override;
  float dragHeight() const override { return designerDrag_ ? designerDragHeight_ : 0.0f; }
  std::optional<render::Camera> takeCameraRequest() override;
  uint64_t pickLayoutRevision() const override;
  // Closing with unsaved work leaves a fresh recovery copy (nothing is lost by closing without
  // saving); closing clean removes the copy, unless the restore question was never answered.
  void closing() override;

  const std::string& selectedActor() const { return actor_; }
  // On closing, the per-frame dump (docs/dump-format.md) of every frame as this window computed
  // it - frames kept from before an edit included - is written to `path` (scripts compare it with
  // a straight `geppetto simulate`). Empty: none.
  void dumpOnClose(std::string path) { dumpPath_ = std::move(path); }
  // The active competence (the Competence menu, or --competence): the file as scenes name it
  // (e.g. "motions/competences/drink.json"); the object and actor menus invoke it.
  void chooseCompetence(const std::string& file);
  // Opens the competence designer's window (the Competence menu's "Designer...").
  void openDesigner();
  // Opens the invoke dialog (Figure 5.8a) for the selected actor and the active competence (the
  // Competence menu's "Invoke dialog...", the actor menu). Shows an error when there is neither.
  void openInvokeDialog();
  // Exclusive access to the simulation (an empty lock when not threaded). Tests and callers that
  // read the Document's simulation while the window runs take it.
  std::unique_lock<std::mutex> simLock() { return bg_ ? bg_->lock() : std::unique_lock<std::mutex>(); }
  // The longest the UI thread waited for the simulation in one call of update/buildFrame, seconds,
  // since the last reset (what the responsiveness benchmark reads).
  double maxUiWait() const { return maxWait_; }
  void resetUiWait() { maxWait_ = 0; }

 private:
  enum class Menu { None, Object, Actor };
  PhysicalObject* objectOfPick(uint32_t pickId) const;
  void objectMenu(int frame);
  void recoveryPrompt();

  void invoke(int frame, const std::string& contact, ContactArgDesc arg, const std::string& what);
  bool competenceMenu(const char* label, int frame, const std::function<ContactArgDesc()>& arg, const std::string& what);
  void ensureDrawer();  // under the simulation lock
  struct Drawn {
    render::RenderScene scene;
    render::CameraTargets cameras;
    uint64_t revision = 0;
    std::string focus;  // the selected actor's focus of attention (object id, or "")
  };
  std::string focusNow() const;  // under the simulation lock, the timeline at the drawn frame
  int loggedFrame_ = -1;
  int loggedReady_ = -1;   // framesReady when last logged (stale/computed lines)
  std::string dumpPath_;
  std::string loggedFocus_;
  void keep(int frame, Drawn d);  // into the hand-over cache (any thread)
  void actorMenu(int frame);
  void paramSliders(CommBundle& bundle, int frame, const char* group);
  bool attentionWired() const;
  void request(int frame, RequestDesc r, const std::string& what);
  void logged(const std::string& what);
  void layout(const std::string& name, float frameWidth = 0);
  template <class F>
  void guarded(F&& f);

  Document& doc_;
  DrawerFactory drawers_;
  FrameDrawer drawer_;
  uint64_t drawerGeneration_ = ~0ull;
  bool log_;
  std::string actor_;         // the selected actor ("" none)
  std::string object_;        // the object whose menu is open
  Menu menu_ = Menu::None;
  bool openPending_ = false;  // open the popup in the next drawWindows (inside an ImGui frame)
  int menuFrames_ = 0;        // UI frames the popup has been open (its layout is logged on the 2nd)
  int menuOpenings_ = 0, laidOutAt_ = -1;
  std::set<std::string> laidOut_;  // widget names logged since the popup opened
  bool addingDestinations_ = false;
  std::string activeSlider_;  // the comm path of the slider being dragged (its steps merge)
  std::string dragObject_;
  int dragFrame_ = -1;
  bool dragMoved_ = false;
  glm::vec3 dragOffset_{0.0f};  // m, object position minus the grabbed ground point
  std::string status_;        // last edit or error, shown in the status window
  double autosave_;           // s, 0: off
  bool recoveryPending_ = false;  // a recovery copy waits for the animator's answer
  double maxWait_ = 0;            // s
  std::string competenceFile_;    // e.g. "motions/competences/drink.json"; "" none
  std::unique_ptr<CompetenceDesignerWindow> designer_;
  int designerFrames_ = 0;
  std::unique_ptr<InvokeDialog> invokeDialog_;
  int invokeFrames_ = 0;
  bool wasPreviewing_ = false;       // the view showed the designer's clip last frame
  uint32_t designerDrag_ = 0;        // the designer's sphere being dragged (0: none)
  float designerDragHeight_ = 0;     // m
  bool designerDragMoved_ = false;
  glm::vec3 designerDragOffset_{0.0f};
  std::string tryFile_;              // "Try on an object": the competence the next object click invokes
  // A window's widget rectangle for scripts, from the window's second frame on and again whenever
  // it moves (lists above it grow); scripts take the latest line.
  void windowLayout(const std::string& name, int windowFrames);
  std::map<std::string, std::string> laidOutDesigner_;  // widget -> its last layout line
  std::vector<std::string> competenceContacts_;
  // Frames the worker drew (hook) or the UI drew itself, by frame; the last one shown stands in
  // while the frame asked for is not ready.
  std::mutex drawnM_;
  std::map<int, Drawn> drawn_;
  int lookAt_ = 0;
  Drawn shown_;
  bool haveShown_ = false;
  std::unique_ptr<BackgroundCompute> bg_;  // last: its worker uses the members above
};

}  // namespace gp::gui
