#include "gui/viewer_app.h"

// GL comes from our own table (gui/render/gl_api.h); GLFW must not pull in GL/gl.h.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>

#include "gui/playback.h"
#include "gui/render/image.h"
#include "gui/render/renderer.h"

namespace gp::gui {

namespace {

std::string g_glfwError;
void onGlfwError(int code, const char* text) { g_glfwError = std::to_string(code) + ": " + (text ? text : "?"); }
void* glfwLoader(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }

// Counts input events so an idle window can sleep; ImGui's backend chains to these.
unsigned g_events = 0;
void onCursor(GLFWwindow*, double, double) { ++g_events; }
void onButton(GLFWwindow*, int, int, int) { ++g_events; }
void onScroll(GLFWwindow*, double, double) { ++g_events; }
void onKey(GLFWwindow*, int, int, int, int) { ++g_events; }
void onSize(GLFWwindow*, int, int) { ++g_events; }

using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Shuts GLFW and ImGui down whatever way the loop ends.
struct Session {
  GLFWwindow* window = nullptr;
  bool imgui = false, glfwBackend = false, glBackend = false;
  ~Session() {
    if (glBackend) ImGui_ImplOpenGL3_Shutdown();
    if (glfwBackend) ImGui_ImplGlfw_Shutdown();
    if (imgui) ImGui::DestroyContext();
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

struct Bounds {
  glm::vec3 lo{1e30f}, hi{-1e30f};
  bool empty() const { return lo.x > hi.x; }
  void add(const render::DrawItem& it) {
    if (!it.mesh) return;
    const glm::vec3 a = it.mesh->boundsMin(), b = it.mesh->boundsMax();
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 c(i & 1 ? b.x : a.x, i & 2 ? b.y : a.y, i & 4 ? b.z : a.z);
      const glm::vec3 w = glm::vec3(it.model * glm::vec4(c, 1.0f));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
  }
};

class App {
 public:
  App(ViewerModel& m, const ViewerOptions& o, GLFWwindow* w)
      : model_(m), opt_(o), win_(w), renderer_(&glfwLoader), playback_(m.frameCount(), m.framesPerSecond()) {
    playback_.seek(o.startFrame);
    if (o.startPlaying) playback_.play();
    cameraSpec_ = o.camera;
    // Start the orbit where the scene's default camera is, so the first mouse drag does not jump.
    render::RenderScene s;
    render::CameraTargets t;
    model_.buildFrame(playback_.frame(), s, t);
    render::validateCameraSpec(cameraSpec_, t);
    orbit_ = render::orbitFromCamera(render::chooseCamera("", t, render::orbitCamera(orbit_)));
    glInfo_ = renderer_.gl().renderer();
  }

  // Something moves on screen without input: playback or a drag in progress.
  bool animating() const { return playback_.playing() || dragButton_ >= 0; }

  // One UI frame; returns false when the window should close.
  bool frame(bool lastFrame) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImGuiIO& io = ImGui::GetIO();
    const double dt = io.DeltaTime;
    uiFps_ = uiFps_ * 0.9 + 0.1 / std::max(1e-4, dt);

    drawMenuBar();
    drawTimeline();
    model_.drawWindows(playback_.frame());
    if (showHelp_) drawHelp();

    model_.update(playback_.frame(), 0.008);
    playback_.advance(dt, model_.framesReady());

    scene_ = render::RenderScene{};
    targets_ = render::CameraTargets{};
    model_.buildFrame(playback_.frame(), scene_, targets_);
    for (auto& it : scene_.items)
      if (selected_ != 0 && it.pickId == selected_) it.highlighted = true;
    scene_.grid = scene_.grid && grid_;
    scene_.overlays &= overlays_;
    if (const auto c = model_.takeCameraRequest()) {
      orbit_ = render::orbitFromCamera(*c);
      cameraSpec_.clear();
    }
    handleViewInput();
    scene_.camera = cameraSpec_.empty() ? render::orbitCamera(orbit_)
                                        : render::chooseCamera(cameraSpec_, targets_, render::orbitCamera(orbit_));
    if (opt_.logEvents && !layoutLogged_) logLayout();
    if (opt_.logEvents && layoutLogged_ && model_.pickLayoutRevision() != pickRevision_) {
      pickRevision_ = model_.pickLayoutRevision();
      logPicks();
    }

    // Draw the 3D view between the menu bar and the timeline, then the interface over it.
    int fbW = 0, fbH = 0, winW = 0, winH = 0;
    glfwGetFramebufferSize(win_, &fbW, &fbH);
    glfwGetWindowSize(win_, &winW, &winH);
    const float scale = winW > 0 ? float(fbW) / float(winW) : 1.0f;
    const int vx = 0, vy = int(std::lround(timelineH_ * scale));
    const int vw = fbW, vh = std::max(1, fbH - int(std::lround((menuH_ + timelineH_) * scale)));
    ImGui::Render();
    renderer_.draw(scene_, vw, vh, vx, vy);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if ((lastFrame || quit_) && !opt_.screenshotPath.empty()) screenshot(fbW, fbH);  // Ctrl+Q ends here too
    glfwSwapBuffers(win_);
    return !quit_;
  }

 private:
  // Region of the 3D view in window coordinates (top-left origin).
  glm::vec2 viewOrigin() const { return {0.0f, menuH_}; }
  glm::vec2 viewSize() const {
    const ImGuiIO& io = ImGui::GetIO();
    return {io.DisplaySize.x, std::max(1.0f, io.DisplaySize.y - menuH_ - timelineH_)};
  }
  bool inView(ImVec2 p) const {
    const glm::vec2 o = viewOrigin(), s = viewSize();
    return p.x >= o.x && p.y >= o.y && p.x < o.x + s.x && p.y < o.y + s.y;
  }
  void takeOverCamera() {
    if (!cameraSpec_.empty()) {
      orbit_ = render::orbitFromCamera(render::chooseCamera(cameraSpec_, targets_, render::orbitCamera(orbit_)));
      cameraSpec_.clear();
    }
  }

  void handleViewInput() {
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureKeyboard) {
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space))) playback_.toggle();
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) playback_.step(-1);
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) playback_.step(+1);
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Home))) playback_.seek(0);
      if (ImGui::IsKeyPressed(GLFW_KEY_F)) frameSelection();
      if (ImGui::IsKeyPressed(GLFW_KEY_G)) grid_ = !grid_;
      if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q)) quit_ = true;
    }
    const bool overUi = io.WantCaptureMouse;
    for (int b = 0; b < 3; ++b)
      if (io.MouseClicked[b] && !overUi && inView(io.MousePos) && dragButton_ < 0) {
        dragButton_ = b;
        // A left press on the selected item may start moving it (the model decides).
        modelDrag_ = false;
        if (b == 0 && !io.KeyShift) {
          const auto hit = pickAt(io.MouseClickedPos[0]);
          if (hit && ((selected_ != 0 && hit->pickId == selected_) || model_.draggable(hit->pickId)))
            modelDrag_ = model_.dragStart(playback_.frame(), *hit);
          if (modelDrag_ && opt_.logEvents) std::printf("drag: start id %u\n", hit->pickId), std::fflush(stdout);
        }
      }
    if (dragButton_ >= 0 && modelDrag_) {
      const bool dragging = io.MouseDragMaxDistanceSqr[dragButton_] > 9.0f;
      if (dragging && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f))
        if (const auto g = groundAt(io.MousePos, model_.dragHeight())) model_.dragTo(playback_.frame(), *g);
      if (io.MouseReleased[dragButton_]) {
        if (!dragging) click(dragButton_, io.MouseClickedPos[dragButton_]);
        model_.dragEnd(playback_.frame());
        if (opt_.logEvents) std::printf("drag: end\n"), std::fflush(stdout);
        dragButton_ = -1;
        modelDrag_ = false;
      }
    } else if (dragButton_ >= 0) {
      // A press that moves less than 3 pixels from where it started is a click, not a drag.
      // The delta of the press frame itself is the jump to the press point, so it is skipped.
      const ImVec2 d = io.MouseDelta;
      const bool dragging = io.MouseDragMaxDistanceSqr[dragButton_] > 9.0f;
      if (dragging && !io.MouseClicked[dragButton_] && (d.x != 0.0f || d.y != 0.0f)) {
        takeOverCamera();
        const bool pan = dragButton_ != 0 || io.KeyShift;
        orbit_ = pan ? render::orbitPan(orbit_, d.x, d.y, viewSize().y) : render::orbitRotate(orbit_, d.x, d.y);
      }
      if (io.MouseReleased[dragButton_]) {
        if (!dragging && (dragButton_ == 0 || dragButton_ == 1)) click(dragButton_, io.MouseClickedPos[dragButton_]);
        dragButton_ = -1;
      }
    }
    if (!overUi && inView(io.MousePos) && io.MouseWheel != 0.0f) {
      takeOverCamera();
      orbit_ = render::orbitZoom(orbit_, io.MouseWheel);
    }
  }

  render::Camera viewCamera() const {
    return cameraSpec_.empty() ? render::orbitCamera(orbit_) : render::chooseCamera(cameraSpec_, targets_, render::orbitCamera(orbit_));
  }
  std::optional<render::PickHit> pickAt(ImVec2 mouse) const {
    render::Picker picker;
    picker.build(scene_);
    return picker.pick(viewCamera(), glm::vec2(mouse.x, mouse.y) - viewOrigin(), glm::ivec2(viewSize()));
  }
  std::optional<glm::vec3> groundAt(ImVec2 mouse, float height = 0.0f) const {
    return render::hitGroundPlane(render::screenRay(viewCamera(), glm::vec2(mouse.x, mouse.y) - viewOrigin(), glm::ivec2(viewSize())),
                                  height);
  }

  void click(int button, ImVec2 mouse) {
    const render::Camera cam =
        cameraSpec_.empty() ? render::orbitCamera(orbit_) : render::chooseCamera(cameraSpec_, targets_, render::orbitCamera(orbit_));
    const glm::vec2 px = glm::vec2(mouse.x, mouse.y) - viewOrigin();
    const glm::ivec2 vp = glm::ivec2(viewSize());
    render::Picker picker;
    picker.build(scene_);
    const auto hit = picker.pick(cam, px, vp);
    const auto ground = render::hitGroundPlane(render::screenRay(cam, px, vp));
    if (button == 0) selected_ = hit ? hit->pickId : 0;
    if (opt_.logEvents) {
      if (hit)
        std::printf("pick: frame %d button %d item %zu id %u at %.3f %.3f %.3f\n", playback_.frame(), button,
                    hit->itemIndex, hit->pickId, hit->point.x, hit->point.y, hit->point.z);
      else if (ground)
        std::printf("pick: frame %d button %d ground at %.3f %.3f %.3f\n", playback_.frame(), button, ground->x,
                    ground->y, ground->z);
      else
        std::printf("pick: frame %d button %d nothing\n", playback_.frame(), button);
      std::fflush(stdout);
    }
    model_.onClick(playback_.frame(), button, hit, ground);
  }

  void frameSelection() {
    Bounds b;
    for (const auto& it : scene_.items)
      if (selected_ == 0 || it.pickId == selected_) b.add(it);
    if (b.empty()) return;
    takeOverCamera();
    orbit_ = render::orbitFrame(orbit_, (b.lo + b.hi) * 0.5f, glm::length(b.hi - b.lo) * 0.5f);
  }

  void drawMenuBar() {
    if (ImGui::BeginMainMenuBar()) {
      if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) quit_ = true;
        ImGui::EndMenu();
      }
      if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Ground grid", "G", &grid_);
        if (ImGui::BeginMenu("Overlays")) {
          for (unsigned k = 0; k < unsigned(render::Overlay::Count); ++k) {
            const auto kind = render::Overlay(k);
            bool on = overlays_ & render::overlayBit(kind);
            if (ImGui::MenuItem(render::overlayName(kind), nullptr, &on))
              overlays_ = on ? overlays_ | render::overlayBit(kind) : overlays_ & ~render::overlayBit(kind);
          }
          ImGui::Separator();
          if (ImGui::MenuItem("All")) overlays_ = render::kAllOverlays;
          if (ImGui::MenuItem("None")) overlays_ = 0;
          ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Camera")) {
          if (ImGui::MenuItem("Free (mouse)", nullptr, cameraSpec_.empty())) takeOverCamera();
          for (const auto& c : targets_.cameras)
            if (ImGui::MenuItem(c.name.c_str(), nullptr, cameraSpec_ == c.name)) cameraSpec_ = c.name;
          for (const auto& a : targets_.actors) {
            const std::string f = "follow:" + a.name, fc = "face:" + a.name;
            if (ImGui::MenuItem(("Follow " + a.name).c_str(), nullptr, cameraSpec_ == f)) cameraSpec_ = f;
            if (ImGui::MenuItem(("Face of " + a.name).c_str(), nullptr, cameraSpec_ == fc)) cameraSpec_ = fc;
          }
          ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Frame selection", "F")) frameSelection();
        ImGui::EndMenu();
      }
      model_.drawMenus();
      if (ImGui::BeginMenu("Help")) {
        ImGui::MenuItem("Controls", nullptr, &showHelp_);
        ImGui::EndMenu();
      }
      char status[160];
      std::snprintf(status, sizeof status, "%s   %.0f UI fps   %s", model_.title().c_str(), uiFps_, glInfo_.c_str());
      const float w = ImGui::CalcTextSize(status).x;
      ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20.0f, ImGui::GetWindowWidth() - w - 12.0f));
      ImGui::TextDisabled("%s", status);
      menuH_ = ImGui::GetWindowSize().y;
      ImGui::EndMainMenuBar();
    }
  }

  void drawTimeline() {
    const ImGuiIO& io = ImGui::GetIO();
    const ImGuiStyle& st = ImGui::GetStyle();
    timelineH_ = ImGui::GetFrameHeightWithSpacing() * 2.0f + st.WindowPadding.y * 2.0f;
    ImGui::SetNextWindowPos(ImVec2(0, io.DisplaySize.y - timelineH_));
    ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, timelineH_));
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoSavedSettings |
                                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus;
    ImGui::Begin("Timeline", nullptr, flags);
    const int count = playback_.frameCount(), ready = std::clamp(model_.framesReady(), 0, count);
    auto button = [&](const char* label, const char* id) {
      const bool pressed = ImGui::Button(label);
      remember(id);
      ImGui::SameLine();
      return pressed;
    };
    if (button("|<", "first")) playback_.seek(0), playback_.pause();
    if (button("<", "back")) playback_.step(-1);
    if (button(playback_.playing() ? "Pause" : " Play ", "play")) playback_.toggle();
    if (button(">", "forward")) playback_.step(+1);
    if (button(">|", "last")) playback_.seek(count - 1), playback_.pause();
    ImGui::Checkbox("Loop", &playback_.loop);
    remember("loop");
    ImGui::SameLine();
    ImGui::Text("frame %d / %d   %.2f s   computed %d%s", playback_.frame(), count - 1,
                playback_.frame() / playback_.fps(), ready, playback_.waiting() ? "   (waiting for frames)" : "");
    ImGui::SetNextItemWidth(-1.0f);
    int f = playback_.frame();
    if (ImGui::SliderInt("##scrub", &f, 0, count - 1, "%d")) playback_.seek(f);
    remember("scrub");
    // The computed range, as a strip along the bottom of the scrub bar.
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    const float x = lo.x + (hi.x - lo.x) * float(ready) / float(count);
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(lo.x, hi.y - 3.0f), ImVec2(x, hi.y), IM_COL32(90, 200, 120, 255));
    ImGui::End();
  }

  void drawHelp() {
    ImGui::SetNextWindowPos(ImVec2(20, menuH_ + 20), ImGuiCond_FirstUseEver);
    ImGui::Begin("Controls", &showHelp_, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::TextUnformatted(
        "Left drag: orbit    Right/middle drag or Shift+left drag: pan    Wheel: zoom\n"
        "Left click: select (and pick)    Left drag on the selected object: move it (a key)\n"
        "F: frame selection    G: grid    Ctrl+Z / Ctrl+Y: undo / redo    Ctrl+S: save\n"
        "Space: play/pause    Left/Right: step    Home: first frame    Ctrl+Q: quit");
    ImGui::End();
  }

  // Item centres for scripts that click the interface (logged once).
  void remember(const char* id) {
    // The first frame's sizes are provisional; log the second's.
    if (!opt_.logEvents || layoutFrames_ != 1) return;
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    std::printf("layout: %s %.0f %.0f %.0f %.0f\n", id, lo.x, lo.y, hi.x, hi.y);
  }
  void logLayout() {
    if (layoutFrames_ == 1) {
      const glm::vec2 o = viewOrigin(), s = viewSize();
      std::printf("layout: view %.0f %.0f %.0f %.0f\n", o.x, o.y, o.x + s.x, o.y + s.y);
      logPicks();
      pickRevision_ = model_.pickLayoutRevision();
    }
    layoutLogged_ = ++layoutFrames_ >= 2;
  }
  // Where each pickable thing is on screen (its bounding box's centre), for scripts to click.
  void logPicks() {
    const glm::vec2 o = viewOrigin(), s = viewSize();
    std::map<uint32_t, Bounds> byId;
    for (const auto& it : scene_.items)
      if (it.pickId != 0) byId[it.pickId].add(it);
    for (const auto& [id, b] : byId)
      if (const auto px = render::projectToPixel(viewCamera(), (b.lo + b.hi) * 0.5f, glm::ivec2(s)))
        std::printf("layout: pick %u %.0f %.0f\n", id, px->x + o.x, px->y + o.y);
    std::fflush(stdout);
  }

  void screenshot(int w, int h) {
    const render::Gl& gl = renderer_.gl();
    render::Image im;
    im.width = w;
    im.height = h;
    im.rgba.resize(size_t(w) * size_t(h) * 4);
    std::vector<uint8_t> raw(im.rgba.size());
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
    const size_t row = size_t(w) * 4;
    for (int y = 0; y < h; ++y) std::copy_n(raw.data() + size_t(h - 1 - y) * row, row, im.rgba.data() + size_t(y) * row);
    render::writePng(opt_.screenshotPath, im);
    std::printf("screenshot: %s\n", opt_.screenshotPath.c_str());
  }

  ViewerModel& model_;
  ViewerOptions opt_;
  GLFWwindow* win_;
  render::Renderer renderer_;
  Playback playback_;
  render::Orbit orbit_;
  std::string cameraSpec_;
  render::RenderScene scene_;
  render::CameraTargets targets_;
  uint32_t overlays_ = render::kAllOverlays;
  bool grid_ = true, showHelp_ = false, quit_ = false, layoutLogged_ = false;
  int layoutFrames_ = 0;
  uint64_t pickRevision_ = 0;
  uint32_t selected_ = 0;
  int dragButton_ = -1;
  bool modelDrag_ = false;  // the left drag in progress moves an item (the model's), not the camera
  float menuH_ = 19.0f, timelineH_ = 60.0f;
  double uiFps_ = 60.0;
  std::string glInfo_;
};

}  // namespace

bool displayNamed() {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (d && *d) || (w && *w);
}

int runViewer(ViewerModel& model, const ViewerOptions& opt) {
  if (!displayNamed()) throw DisplayUnavailable("no display (DISPLAY is not set)");
  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) throw DisplayUnavailable("cannot open the display: " + g_glfwError);
  Session session;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 4);
  const std::string title = "Geppetto - " + model.title();
  session.window = glfwCreateWindow(opt.width, opt.height, title.c_str(), nullptr, nullptr);
  if (!session.window) throw DisplayUnavailable("cannot open an OpenGL 3.3 core window: " + g_glfwError);
  GLFWwindow* win = session.window;
  glfwMakeContextCurrent(win);
  glfwSwapInterval(1);
  // Our callbacks first: ImGui's backend chains to them.
  glfwSetCursorPosCallback(win, onCursor);
  glfwSetMouseButtonCallback(win, onButton);
  glfwSetScrollCallback(win, onScroll);
  glfwSetKeyCallback(win, onKey);
  glfwSetWindowSizeCallback(win, onSize);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  session.imgui = true;
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini littering the working directory
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0.0f;
  session.glfwBackend = ImGui_ImplGlfw_InitForOpenGL(win, true);
  session.glBackend = ImGui_ImplOpenGL3_Init("#version 330 core");
  if (!session.glfwBackend || !session.glBackend) throw Error("viewer: ImGui's GLFW/OpenGL 3 backend did not start");

  App app(model, opt, win);
  const auto start = Clock::now();
  auto next = start;
  unsigned seenEvents = g_events;
  for (int n = 1;; ++n) {
    const double elapsed = seconds(Clock::now() - start);
    const bool last = glfwWindowShouldClose(win) || (opt.quitAfterSeconds > 0 && elapsed >= opt.quitAfterSeconds) ||
                      (opt.quitAfterFrames > 0 && n >= opt.quitAfterFrames);
    if (!app.frame(last) || last) break;
    // Frame cap (Xvfb ignores the swap interval), then an idle window sleeps until input.
    next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / std::max(1.0, opt.maxUiFps)));
    auto deadline = [&](Clock::time_point t) {
      if (opt.quitAfterSeconds > 0) t = std::min(t, start + std::chrono::duration_cast<Clock::duration>(
                                                              std::chrono::duration<double>(opt.quitAfterSeconds)));
      return t;
    };
    for (auto now = Clock::now(), until = deadline(next); now < until; now = Clock::now())
      glfwWaitEventsTimeout(seconds(until - now));
    if (next < Clock::now()) next = Clock::now();
    const bool busy = g_events != seenEvents || app.animating() || model.framesReady() < model.frameCount();
    if (!busy) {
      const auto until = deadline(Clock::now() + std::chrono::milliseconds(250));
      if (Clock::now() < until) glfwWaitEventsTimeout(seconds(until - Clock::now()));
    }
    seenEvents = g_events;
    glfwPollEvents();
  }
  model.closing();
  return 0;
}

}  // namespace gp::gui
