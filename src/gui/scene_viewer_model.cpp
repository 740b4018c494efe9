#include "gui/scene_viewer_model.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>

#include "agents/competence/competence.h"
#include <cmath>
#include <cstdio>

namespace gp::gui {

namespace {
// Disabled widgets (ImGui 1.86 has BeginDisabled) with a tooltip saying why.
void disabledItem(const char* label, const char* why) {
  ImGui::BeginDisabled();
  ImGui::MenuItem(label);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", why);
}
}  // namespace

SceneViewerModel::SceneViewerModel(Document& doc, DrawerFactory drawers, bool logEvents, double autosaveSeconds, bool threaded)
    : doc_(doc), drawers_(std::move(drawers)), log_(logEvents), autosave_(std::max(0.0, autosaveSeconds)) {
  if (!doc_.scene().actors.empty()) actor_ = doc_.scene().actors.front().id;
  recoveryPending_ = Document::hasRecovery(doc_.path());
  if (recoveryPending_ && log_) std::printf("recovery: %s\n", Document::recoveryPath(doc_.path()).c_str()), std::fflush(stdout);
  if (threaded) {
    // The worker draws the looked-at frame as soon as it is computed (and frames the UI asks
    // for), under the simulation lock; the UI thread only copies the result.
    bg_ = std::make_unique<BackgroundCompute>(doc_, [this](int frame) {
      ensureDrawer();
      Drawn d;
      drawer_(frame, d.scene, d.cameras);
      d.revision = doc_.revision();
      if (log_) d.focus = focusNow();
      keep(frame, std::move(d));
    });
  }
}

SceneViewerModel::~SceneViewerModel() { bg_.reset(); }  // the worker stops before the members go

void SceneViewerModel::windowLayout(const std::string& name, int windowFrames) {
  if (!log_ || windowFrames < 2) return;
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  char line[256];
  std::snprintf(line, sizeof line, "layout: %s %.0f %.0f %.0f %.0f", name.c_str(), lo.x, lo.y, hi.x, hi.y);
  std::string& last = laidOutDesigner_[name];
  if (last == line) return;
  last = line;
  std::printf("%s\n", line), std::fflush(stdout);
}

void SceneViewerModel::openDesigner() {
  if (!designer_)
    designer_ = std::make_unique<CompetenceDesignerWindow>(
        [this](const std::string& name) { windowLayout(name, designerFrames_); },
        [this](const std::string& what) {
          if (!what.empty()) logged("designer: " + what);
        });
  designer_->open = true;
}

void SceneViewerModel::openInvokeDialog() {
  guarded([&] {
    if (actor_.empty()) throw Error("invoke: select an actor first (click it)");
    if (competenceFile_.empty()) throw Error("invoke: choose a competence in the Competence menu first");
    if (!invokeDialog_)
      invokeDialog_ = std::make_unique<InvokeDialog>(
          doc_, [this](const std::string& name) { windowLayout(name, invokeFrames_); },
          [this](const std::string& what) { logged("invoke dialog: " + what); }, [this] { return simLock(); });
    invokeDialog_->show(actor_, competenceFile_);
    invokeFrames_ = 0;
    logged("invoke dialog for " + actor_ + " (" + competenceFile_ + ")");
  });
}

void SceneViewerModel::chooseCompetence(const std::string& file) {
  guarded([&] {
    const Competence c = loadCompetence(resolveAssetPath(doc_.scene(), file));
    competenceFile_ = file;
    competenceContacts_.clear();
    for (const ContactArg& a : c.contacts) competenceContacts_.push_back(a.name);
    logged("competence " + file + (c.name.empty() ? "" : " (" + c.name + ")"));
  });
}

void SceneViewerModel::invoke(int frame, const std::string& contact, ContactArgDesc arg, const std::string& what) {
  CompetenceInvocationDesc inv;
  inv.time = frame / doc_.scene().fps;
  inv.file = competenceFile_;
  inv.contacts[contact] = std::move(arg);
  guarded([&] {
    doc_.invokeCompetence(actor_, inv);
    logged(what);
  });
}

// A submenu of the active competence's contacts; choosing one invokes (or completes) the competence
// at `frame` with arg() for that contact. Returns true when an item was chosen.
bool SceneViewerModel::competenceMenu(const char* label, int frame, const std::function<ContactArgDesc()>& arg,
                                      const std::string& what) {
  if (competenceFile_.empty()) {
    disabledItem(label, "choose a competence in the Competence menu first");
    layout(std::string("action.") + label);
    return false;
  }
  bool chosen = false;
  if (ImGui::BeginMenu(label)) {
    for (const std::string& c : competenceContacts_) {
      if (ImGui::MenuItem(("as " + c).c_str())) {
        invoke(frame, c, arg(), what + " as " + c + " (" + actor_ + ", " + competenceFile_ + ", frame " + std::to_string(frame) + ")");
        chosen = true;
      }
      layout(std::string("competence.") + c);
    }
    ImGui::EndMenu();
  }
  layout(std::string("action.") + label);
  return chosen;
}

std::string SceneViewerModel::focusNow() const {
  const CommBase* c = actor_.empty() ? nullptr : doc_.sim().timeline().root().find("actors." + actor_ + ".gaze.focus_object");
  if (!c || c->type() != typeid(int) || !c->hasValue()) return {};
  const int i = *static_cast<const Comm<int>*>(c)->ptr();
  return i >= 0 && static_cast<size_t>(i) < doc_.sim().world().size() ? doc_.sim().world().object(static_cast<uint32_t>(i)).id() : std::string();
}

void SceneViewerModel::ensureDrawer() {
  if (drawerGeneration_ != doc_.generation() || !drawer_) {
    drawer_ = drawers_(doc_.sim());
    drawerGeneration_ = doc_.generation();
  }
}

void SceneViewerModel::keep(int frame, Drawn d) {
  std::lock_guard<std::mutex> l(drawnM_);
  drawn_[frame] = std::move(d);
  // A few frames around the one looked at are enough: the rest are drawn again when needed.
  while (drawn_.size() > 32) {
    auto lo = drawn_.begin(), hi = std::prev(drawn_.end());
    drawn_.erase(std::abs(lo->first - lookAt_) > std::abs(hi->first - lookAt_) ? lo : hi);
  }
}

std::string SceneViewerModel::title() const {
  const std::string name = doc_.path().empty() ? std::string("untitled scene") : doc_.path();
  return doc_.dirty() ? name + " (unsaved)" : name;
}

void SceneViewerModel::update(int currentFrame, double budgetSeconds) {
  if (bg_) {
    lookAt_ = currentFrame;
    bg_->lookAt(currentFrame);
    // A menu or a drag reads the simulation every UI frame: park the worker meanwhile.
    bg_->hold(menu_ != Menu::None || !dragObject_.empty() || recoveryPending_);
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    doc_.computeSlice(currentFrame, budgetSeconds);
    maxWait_ = std::max(maxWait_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (log_) {
    // For scripts: where an edit staled the timeline from, and when it is whole again.
    const int ready = framesReady();
    if (loggedReady_ >= 0 && ready < loggedReady_) std::printf("stale: frames from %d\n", ready), std::fflush(stdout);
    if (ready == frameCount() && loggedReady_ != ready) std::printf("computed: all %d frames\n", ready), std::fflush(stdout);
    loggedReady_ = ready;
  }
  if (autosave_ > 0 && !recoveryPending_) {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    guarded([&] {
      if (doc_.autosave(now, autosave_)) logged("autosaved to " + Document::recoveryPath(doc_.path()));
    });
  }
}

void SceneViewerModel::closing() {
  if (!dumpPath_.empty()) {
    guarded([&] {
      auto lock = simLock();
      // The frames still stale are computed first; the rest come from the timeline's cache, as shown.
      while (doc_.framesReady() < doc_.scene().frames) doc_.computeSlice(doc_.scene().frames - 1, 1.0);
      std::ofstream out(dumpPath_, std::ios::binary | std::ios::trunc);
      if (!out) throw Error(dumpPath_ + ": cannot open the dump file for writing");
      for (int f = 0; f < doc_.scene().frames; ++f) {
        doc_.sim().timeline().goTo(f);
        out << doc_.sim().frameRecord().dump() << '\n';
      }
      if (!out.flush()) throw Error(dumpPath_ + ": writing the dump failed");
      logged("dump written to " + dumpPath_);
    });
  }
  if (recoveryPending_) return;  // never answered: keep the copy for next time
  guarded([&] {
    if (doc_.dirty()) doc_.writeRecovery(), logged("unsaved work kept in " + Document::recoveryPath(doc_.path()));
    else doc_.discardRecovery();
  });
}

void SceneViewerModel::recoveryPrompt() {
  if (!recoveryPending_) return;
  if (!ImGui::IsPopupOpen("Restore unsaved work?")) ImGui::OpenPopup("Restore unsaved work?");
  if (!ImGui::BeginPopupModal("Restore unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ++menuFrames_;
  ImGui::TextUnformatted("The last session ended with unsaved changes to this scene.");
  ImGui::Text("A copy is in %s.", Document::recoveryPath(doc_.path()).c_str());
  if (ImGui::Button("Restore")) {
    recoveryPending_ = false;
    guarded([&] {
      auto lock = simLock();
      doc_.restoreRecovery(), logged("restored " + Document::recoveryPath(doc_.path()));
    });
    ImGui::CloseCurrentPopup();
  }
  layout("recovery_restore");
  ImGui::SameLine();
  if (ImGui::Button("Discard")) {
    recoveryPending_ = false;
    doc_.discardRecovery();
    logged("discarded the recovery copy");
    ImGui::CloseCurrentPopup();
  }
  layout("recovery_discard");
  ImGui::EndPopup();
}

void SceneViewerModel::buildFrame(int frame, render::RenderScene& scene, render::CameraTargets& cameras) {
  if (designer_ && designer_->previewing()) {
    // The clip being designed, in the motion frame, instead of the scene (Figure 5.7).
    guarded([&] { designer_->buildPreview(scene, cameras); });
    return;
  }
  // Only frames already computed are drawn (the first one is computed if need be), so drawing
  // never waits on the simulation.
  const int ready = framesReady();
  const int f = ready > 0 ? std::min(frame, ready - 1) : 0;
  if (!bg_) {
    const auto t0 = std::chrono::steady_clock::now();
    ensureDrawer();
    drawer_(f, scene, cameras);
    maxWait_ = std::max(maxWait_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    const uint64_t rev = doc_.revision();
    bool have = false;
    {
      std::lock_guard<std::mutex> l(drawnM_);
      auto it = drawn_.find(f);
      if (it != drawn_.end() && it->second.revision == rev) shown_ = it->second, have = true;
    }
    if (!have && ready > 0) {
      // The worker is between frames (or idle): draw it here; otherwise ask the worker for it and
      // show the last picture meanwhile.
      auto l = bg_->tryLock();
      if (l.owns_lock() && f < doc_.framesReady()) {
        ensureDrawer();
        Drawn d;
        drawer_(f, d.scene, d.cameras);
        d.revision = rev;
        if (log_) d.focus = focusNow();
        shown_ = d;
        keep(f, std::move(d));
        have = true;
      } else {
        bg_->request(f);
      }
    }
    maxWait_ = std::max(maxWait_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (have) haveShown_ = true;
    if (have && log_ && (f != loggedFrame_ || shown_.focus != loggedFocus_)) {
      // For scripts: what the window shows, frame by frame, and whom the selected actor attends to.
      std::printf("shown: frame %d focus %s=%s\n", f, actor_.c_str(), shown_.focus.empty() ? "-" : shown_.focus.c_str());
      std::fflush(stdout);
      loggedFrame_ = f, loggedFocus_ = shown_.focus;
    }
    if (haveShown_) {
      scene = shown_.scene;
      cameras = shown_.cameras;
    }
  }
  // Destinations of the selected actor: small markers on the ground.
  for (const ActorDesc& a : doc_.scene().actors) {
    if (a.id != actor_) continue;
    for (const glm::vec3& d : a.destinations) {
      render::Line l;
      l.colour = glm::vec3(1.0f, 0.5f, 0.1f);
      l.onTop = true;
      l.a = d + glm::vec3(-0.15f, 0.02f, 0), l.b = d + glm::vec3(0.15f, 0.02f, 0);
      scene.lines.push_back(l);
      l.a = d + glm::vec3(0, 0.02f, -0.15f), l.b = d + glm::vec3(0, 0.02f, 0.15f);
      scene.lines.push_back(l);
    }
  }
}

void SceneViewerModel::logged(const std::string& what) {
  status_ = what;
  if (log_) std::printf("edit: %s\n", what.c_str()), std::fflush(stdout);
}

template <class F>
void SceneViewerModel::guarded(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    status_ = std::string("error: ") + e.what();
    if (log_) std::printf("error: %s\n", e.what()), std::fflush(stdout);
  }
}

void SceneViewerModel::layout(const std::string& name, float frameWidth) {
  // The popup's second frame has its final sizes; a submenu's items are logged the first time they
  // are drawn after that.
  if (!log_ || menuFrames_ < 2) return;
  if (menuFrames_ == 2 && laidOutAt_ != menuOpenings_) laidOut_.clear(), laidOutAt_ = menuOpenings_;
  if (!laidOut_.insert(name).second) return;
  const ImVec2 lo = ImGui::GetItemRectMin();
  ImVec2 hi = ImGui::GetItemRectMax();
  if (frameWidth > 0) hi.x = lo.x + frameWidth;  // the slider itself, without its label
  std::printf("layout: %s %.0f %.0f %.0f %.0f\n", name.c_str(), lo.x, lo.y, hi.x, hi.y);
  std::fflush(stdout);
}

PhysicalObject* SceneViewerModel::objectOfPick(uint32_t pickId) const {
  const auto& all = doc_.sim().world().all();
  if (pickId == 0 || pickId > all.size()) return nullptr;
  return all[pickId - 1];
}

bool SceneViewerModel::draggable(uint32_t pickId) const { return designer_ && designer_->isSphere(pickId); }

std::optional<render::Camera> SceneViewerModel::takeCameraRequest() {
  const bool now = designer_ && designer_->previewing();
  const bool ended = wasPreviewing_ && !now;
  wasPreviewing_ = now;
  if (ended && !doc_.scene().cameras.empty()) {
    // Back from the designer's clip to the scene: the scene's first camera again.
    const CameraDesc& d = doc_.scene().cameras.front();
    render::Camera c;
    c.eye = d.position, c.target = d.target, c.fovyDeg = static_cast<float>(d.fov_deg);
    return c;
  }
  return designer_ ? designer_->takeCameraRequest() : std::nullopt;
}

uint64_t SceneViewerModel::pickLayoutRevision() const {
  return designer_ ? designer_->viewRevision() * 2 + (designer_->previewing() ? 1 : 0) : 0;
}

void SceneViewerModel::onClick(int frame, int button, const std::optional<render::PickHit>& hit,
                               const std::optional<glm::vec3>& ground) {
  (void)button;
  if (designer_ && designer_->previewing()) return;  // the view shows the designer's clip: no scene objects to click
  auto lock = simLock();
  if (!tryFile_.empty() && hit) {
    // "Try on an object": the competence being designed, invoked on this object by the selected
    // actor at this frame, its first contact with points (the one the hands reach for) taking it.
    if (const PhysicalObject* o = objectOfPick(hit->pickId); o && o->id() != actor_) {
      const std::string file = std::exchange(tryFile_, std::string());
      guarded([&] {
        if (actor_.empty()) throw Error("try: the scene has no actor to try the competence");
        const Competence c = loadCompetence(file);
        std::string contact;
        for (const ContactArg& a : c.contacts)
          if (contact.empty() && !a.secondary()) contact = a.name;
        if (contact.empty() && !c.contacts.empty()) contact = c.contacts.front().name;
        if (contact.empty()) throw Error("try: the competence has no contact to give the object to");
        CompetenceInvocationDesc inv;
        inv.time = frame / doc_.scene().fps;
        inv.file = file;
        inv.contacts[contact] = o->id();
        doc_.invokeCompetence(actor_, inv);
        lock.unlock();
        chooseCompetence(file);
        logged("designer: tried " + file + " on " + o->id() + " as " + contact + " (" + actor_ + ", frame " +
               std::to_string(frame) + "); play to see it");
      });
      return;
    }
  }
  if (!hit && ground && addingDestinations_ && !actor_.empty()) {
    guarded([&] {
      doc_.addDestination(actor_, *ground);
      logged("destination for " + actor_ + " at " + std::to_string(ground->x) + " " + std::to_string(ground->z));
    });
    return;
  }
  PhysicalObject* o = hit ? objectOfPick(hit->pickId) : nullptr;
  if (!o) {
    menu_ = Menu::None;
    return;
  }
  (void)frame;
  if (*o->person.ptr() && doc_.sim().findActor(o->id())) {
    actor_ = o->id();
    menu_ = Menu::Actor;
    if (log_) std::printf("select: actor %s\n", actor_.c_str()), std::fflush(stdout);
  } else {
    object_ = o->id();
    menu_ = Menu::Object;
  }
  openPending_ = true;
  menuFrames_ = 0;
  ++menuOpenings_;
}

bool SceneViewerModel::dragStart(int frame, const render::PickHit& hit) {
  if (designer_ && designer_->previewing()) {
    const auto p = designer_->spherePosition(hit.pickId);
    if (!p) return false;
    designerDrag_ = hit.pickId;
    designerDragHeight_ = p->y;
    designerDragMoved_ = false;
    return true;
  }
  auto lock = simLock();
  PhysicalObject* o = objectOfPick(hit.pickId);
  if (!o) return false;
  dragObject_ = o->id();
  dragFrame_ = frame;
  dragMoved_ = false;
  return true;
}

void SceneViewerModel::dragTo(int frame, const glm::vec3& ground) {
  (void)frame;
  if (designerDrag_) {
    // On the horizontal plane through the sphere, keeping the offset from where it was grabbed.
    const auto p = designer_ ? designer_->spherePosition(designerDrag_) : std::nullopt;
    if (!p) return;
    if (!designerDragMoved_) designerDragOffset_ = *p - glm::vec3(ground.x, p->y, ground.z);
    designerDragMoved_ = true;
    designer_->dragSphere(designerDrag_, glm::vec3(ground.x, designerDragHeight_, ground.z) + designerDragOffset_);
    return;
  }
  if (dragObject_.empty()) return;
  auto lock = simLock();
  // The object keeps its offset from the ground point first grabbed (the cursor is usually on its
  // side or top, not on its foot), so it does not jump at the first move.
  if (!dragMoved_) {
    const PhysicalObject* o = doc_.sim().world().find(dragObject_);
    dragOffset_ = o ? *o->position.ptr() - glm::vec3(ground.x, 0.0f, ground.z) : glm::vec3(0.0f);
    dragOffset_.y = 0.0f;
  }
  guarded([&] {
    doc_.moveObject(dragObject_, dragFrame_, glm::vec3(ground.x, 0.0f, ground.z) + dragOffset_, /*mergeWithLast=*/dragMoved_);
    dragMoved_ = true;
  });
}

void SceneViewerModel::dragEnd(int frame) {
  (void)frame;
  if (designerDrag_) {
    if (designerDragMoved_ && designer_) designer_->dragSphereEnd(designerDrag_);
    designerDrag_ = 0;
    designerDragMoved_ = false;
    return;
  }
  auto lock = simLock();
  if (dragMoved_) {
    const PhysicalObject* o = doc_.sim().world().find(dragObject_);
    const glm::vec3 p = o ? o->position.keys().at(dragFrame_)->value : glm::vec3(0);
    char buf[160];
    std::snprintf(buf, sizeof buf, "move %s at frame %d to %.3f %.3f %.3f", dragObject_.c_str(), dragFrame_, p.x, p.y, p.z);
    logged(buf);
  }
  dragObject_.clear();
  dragMoved_ = false;
}

bool SceneViewerModel::attentionWired() const {
  if (actor_.empty()) return false;
  const CommBundle& root = doc_.sim().timeline().root();
  return root.find("actors." + actor_ + ".requests.in") && root.find("actors." + actor_ + ".gaze.focus_object");
}

void SceneViewerModel::request(int frame, RequestDesc r, const std::string& what) {
  r.time = frame / doc_.scene().fps;
  guarded([&] {
    doc_.addRequest(actor_, r);
    logged(what);
  });
}

void SceneViewerModel::drawMenus() {
  if (ImGui::BeginMenu("Edit")) {
    auto lock = simLock();  // parks the UI only while the menu is open
    const std::string u = doc_.canUndo() ? "Undo " + doc_.undoLabel() : std::string("Undo");
    const std::string r = doc_.canRedo() ? "Redo " + doc_.redoLabel() : std::string("Redo");
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc_.canUndo())) doc_.undo(), logged("undo");
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc_.canRedo())) doc_.redo(), logged("redo");
    ImGui::Separator();
    if (ImGui::MenuItem("Save", "Ctrl+S", false, !doc_.path().empty()))
      guarded([&] { doc_.save(), logged("saved " + doc_.path()); });
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Competence")) {
    // The shipped competences (motions/competences/); the active one is what the menus invoke.
    std::vector<std::string> files;
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::path(GEPPETTO_SOURCE_DIR) / "motions" / "competences";
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().extension() == ".json") files.push_back("motions/competences/" + e.path().filename().string());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files)
      if (ImGui::MenuItem(f.c_str(), nullptr, f == competenceFile_)) chooseCompetence(f);
    ImGui::Separator();
    if (ImGui::MenuItem("Invoke dialog...", nullptr, false, !competenceFile_.empty() && !actor_.empty())) openInvokeDialog();
    if (ImGui::MenuItem("Designer...")) openDesigner();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Actor")) {
    for (const auto& a : doc_.sim().actors())
      if (ImGui::MenuItem(a->id().c_str(), nullptr, a->id() == actor_)) actor_ = a->id();
    ImGui::EndMenu();
  }
}

void SceneViewerModel::paramSliders(CommBundle& bundle, int frame, const char* group) {
  for (const std::string& name : bundle.commOrder()) {
    CommBase* c = bundle.find(name);
    if (!c || c->kind() == CommKind::Continuous) continue;
    const CommInfo& info = c->info();
    const std::string id = name + "##" + c->path();
    const float frameWidth = ImGui::CalcItemWidth();
    bool changed = false;
    double v = 0;
    if (c->type() == typeid(double)) {
      float f = static_cast<float>(*static_cast<Comm<double>*>(c)->ptr());
      changed = std::isfinite(info.min) && std::isfinite(info.max)
                    ? ImGui::SliderFloat(id.c_str(), &f, float(info.min), float(info.max), "%.3f")
                    : ImGui::DragFloat(id.c_str(), &f, 0.01f, 0, 0, "%.3f");
      v = f;
    } else if (c->type() == typeid(int)) {
      int i = *static_cast<Comm<int>*>(c)->ptr();
      const int lo = std::isfinite(info.min) ? int(info.min) : 0, hi = std::isfinite(info.max) ? int(info.max) : 100;
      changed = ImGui::SliderInt(id.c_str(), &i, lo, hi);
      v = i;
    } else if (c->type() == typeid(bool)) {
      bool b = *static_cast<Comm<bool>*>(c)->ptr();
      changed = ImGui::Checkbox(id.c_str(), &b);
      v = b ? 1 : 0;
    } else {
      continue;  // directions and text: not slider material
    }
    layout(std::string(group) + "." + name, c->type() == typeid(bool) ? 0.0f : frameWidth);
    if (ImGui::IsItemHovered() && !info.doc.empty()) ImGui::SetTooltip("%s\n%s", c->path().c_str(), info.doc.c_str());
    if (changed) {
      const std::string path = c->path();
      guarded([&] {
        const double w = doc_.setComm(path, frame, v, /*mergeWithLast=*/activeSlider_ == path);
        activeSlider_ = path;
        logged("set " + path + " = " + std::to_string(w) + " at frame " + std::to_string(frame));
      });
    }
    if (ImGui::IsItemDeactivated()) activeSlider_.clear();
  }
}

void SceneViewerModel::objectMenu(int frame) {
  PhysicalObject* o = doc_.sim().world().find(object_);
  if (!o) return ImGui::CloseCurrentPopup();
  ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "%s", o->id().c_str());
  const glm::vec3 p = *o->position.ptr();
  ImGui::TextDisabled("at %.2f %.2f %.2f m, frame %d", p.x, p.y, p.z, frame);
  ImGui::Separator();
  ImGui::TextUnformatted("Features");
  if (o->features().commOrder().empty()) ImGui::TextDisabled("  (none)");
  paramSliders(o->features(), frame, "feature");
  ImGui::TextUnformatted("Flags");
  for (Comm<bool>* f : {&o->moving, &o->avoid, &o->occluding}) {
    bool b = *f->ptr();
    const std::string name = f->path().substr(f->path().rfind('.') + 1);
    if (ImGui::Checkbox(name.c_str(), &b))
      guarded([&] {
        doc_.setComm(f->path(), frame, b ? 1 : 0);
        logged("set " + f->path() + " = " + (b ? "true" : "false"));
      });
    layout("flag." + name);
    ImGui::SameLine();
  }
  ImGui::NewLine();
  ImGui::Separator();
  if (actor_.empty()) {
    ImGui::TextDisabled("no actor to act (the scene has none)");
    return;
  }
  ImGui::Text("%s can:", actor_.c_str());
  const bool attention = attentionWired();
  const char* noAttention = "needs the attention manager (src/agents/attention) running in the Simulation";
  struct Act {
    const char* label;
    RequestDesc::Kind kind;
    int glance;
  };
  const Act acts[] = {{"Glance at it", RequestDesc::Immediate, 1},
                      {"Gaze at it", RequestDesc::Immediate, 0},
                      {"Monitor it", RequestDesc::Monitor, -1},
                      {"Stop monitoring it", RequestDesc::Purge, -1}};
  for (const Act& a : acts) {
    if (!attention) {
      disabledItem(a.label, noAttention);
    } else {
      if (ImGui::MenuItem(a.label)) {
        RequestDesc r;
        r.kind = a.kind;
        r.target = RequestDesc::Object;
        r.object = o->id();
        r.glance = a.glance;
        if (a.kind == RequestDesc::Monitor) r.interval = 2.0;  // s between looks
        request(frame, r, std::string(a.label) + " (" + actor_ + ", " + o->id() + ", frame " + std::to_string(frame) + ")");
        ImGui::CloseCurrentPopup();
      }
    }
    layout(std::string("action.") + a.label);
  }
  if (!doc_.sim().timeline().root().find("actors." + actor_ + ".walk.request")) {
    disabledItem("Walk to it", "this actor has no walking agent (no walking clip)");
  } else if (ImGui::MenuItem("Walk to it")) {
    WalkToDesc w;
    w.time = frame / doc_.scene().fps;
    w.object = o->id();
    guarded([&] {
      doc_.addWalk(actor_, w);
      logged("Walk to it (" + actor_ + ", " + o->id() + ", frame " + std::to_string(frame) + ")");
    });
    ImGui::CloseCurrentPopup();
  }
  layout("action.Walk to it");
  const std::string id = o->id();
  if (competenceMenu("Invoke competence", frame, [&] { return ContactArgDesc(id); }, "invoke on " + id)) ImGui::CloseCurrentPopup();
}

void SceneViewerModel::actorMenu(int frame) {
  const Actor* a = doc_.sim().findActor(actor_);
  if (!a) return ImGui::CloseCurrentPopup();
  ImGui::TextColored(ImVec4(0.5f, 0.9f, 1, 1), "%s (selected)", a->id().c_str());
  ImGui::TextDisabled("parameters are keyed at frame %d", frame);
  ImGui::Separator();
  if (ImGui::CollapsingHeader("Attention (4.4.5)", ImGuiTreeNodeFlags_DefaultOpen)) paramSliders(a->attention(), frame, "attention");
  if (ImGui::CollapsingHeader("Walking (chapter 6)")) paramSliders(a->walking(), frame, "walking");
  if (ImGui::CollapsingHeader("Destinations", ImGuiTreeNodeFlags_DefaultOpen)) {
    const ActorDesc* d = nullptr;
    for (const ActorDesc& x : doc_.scene().actors)
      if (x.id == actor_) d = &x;
    if (d) {
      for (size_t i = 0; i < d->destinations.size(); ++i) {
        const glm::vec3 p = d->destinations[i];
        ImGui::Text("%zu: %.2f %.2f %.2f", i, p.x, p.y, p.z);
        ImGui::SameLine();
        if (ImGui::SmallButton(("remove##dest" + std::to_string(i)).c_str())) {
          guarded([&] {
            doc_.removeDestination(actor_, i);
            logged("removed destination " + std::to_string(i) + " of " + actor_);
          });
          break;
        }
      }
    }
    ImGui::Checkbox("Add destinations by clicking the ground", &addingDestinations_);
    layout("destinations.add");
    ImGui::TextDisabled("(walking agents, chapter 6, will follow them)");
  }
  ImGui::Separator();
  if (competenceMenu("Search for a target for a contact", frame, [] { return ContactArgDesc(ContactSearch{}); }, "search"))
    ImGui::CloseCurrentPopup();
  if (competenceMenu("React to approaching objects for a contact", frame, [] { return ContactArgDesc(ContactReact{}); }, "react"))
    ImGui::CloseCurrentPopup();
  if (competenceFile_.empty()) {
    disabledItem("Invoke with coordinates and parameters...", "choose a competence in the Competence menu first");
  } else if (ImGui::MenuItem("Invoke with coordinates and parameters...")) {
    openInvokeDialog();
    ImGui::CloseCurrentPopup();
  }
  layout("action.Invoke dialog");
}

void SceneViewerModel::drawWindows(int currentFrame) {
  const ImGuiIO& io = ImGui::GetIO();
  if (recoveryPending_) {
    recoveryPrompt();
    if (!recoveryPending_) menuFrames_ = 0;
    return;  // modal: nothing else until it is answered
  }
  // Menus read comm values and every key edits: both under the simulation lock, with the
  // timeline brought to the frame shown (the worker leaves it wherever it was computing).
  std::unique_lock<std::mutex> lock;
  const bool menuOpen = openPending_ || ImGui::IsPopupOpen("object_menu") || ImGui::IsPopupOpen("actor_menu");
  if (menu_ != Menu::None && !menuOpen && !openPending_) menu_ = Menu::None;  // closed by a click outside
  if (bg_ && (menuOpen || (!io.WantTextInput && io.KeyCtrl))) {
    lock = simLock();
    if (currentFrame < doc_.framesReady()) doc_.sim().timeline().goTo(currentFrame);
  }
  if (!io.WantTextInput && io.KeyCtrl) {
    if (ImGui::IsKeyPressed('Z') && doc_.canUndo()) doc_.undo(), logged("undo");
    if (ImGui::IsKeyPressed('Y') && doc_.canRedo()) doc_.redo(), logged("redo");
    if (ImGui::IsKeyPressed('S') && !doc_.path().empty()) guarded([&] { doc_.save(), logged("saved " + doc_.path()); });
  }
  if (openPending_) {
    ImGui::OpenPopup(menu_ == Menu::Actor ? "actor_menu" : "object_menu");
    openPending_ = false;
  }
  ImGui::SetNextWindowSizeConstraints(ImVec2(340, 0), ImVec2(460, io.DisplaySize.y * 0.8f));
  if (ImGui::BeginPopup("object_menu")) {
    ++menuFrames_;
    objectMenu(currentFrame);
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowSizeConstraints(ImVec2(380, 0), ImVec2(480, io.DisplaySize.y * 0.8f));
  if (ImGui::BeginPopup("actor_menu")) {
    ++menuFrames_;
    actorMenu(currentFrame);
    ImGui::EndPopup();
  }
  if (designer_ && designer_->open) {
    ++designerFrames_;
    designer_->draw();
    if (std::string f = designer_->takeTryRequest(); !f.empty()) {
      tryFile_ = f;
      status_ = "click an object to try " + f + " on it (" + (actor_.empty() ? std::string("no actor") : actor_) + ")";
      if (log_) std::printf("edit: designer: try %s: click an object\n", f.c_str()), std::fflush(stdout);
    }
  }
  if (invokeDialog_ && invokeDialog_->open) {
    ++invokeFrames_;
    invokeDialog_->draw(currentFrame);
  }
  // A status line over the view's bottom-left corner: the selection and the last edit.
  ImGui::SetNextWindowPos(ImVec2(8, io.DisplaySize.y - 110), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs);
  ImGui::Text("actor: %s   computed %d/%d%s", actor_.empty() ? "(none)" : actor_.c_str(), framesReady(),
              doc_.scene().frames, addingDestinations_ ? "   click the ground to add destinations" : "");
  if (!status_.empty()) ImGui::TextUnformatted(status_.c_str());
  ImGui::End();
}

}  // namespace gp::gui
