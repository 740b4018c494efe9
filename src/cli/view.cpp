// geppetto view: the authoring window on a scene. Without a display it says so and renders a
// short preview with the headless renderer instead.
#ifdef GEPPETTO_HAVE_GUI
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/render_source.h"
#include "comms/error.h"
#include "gui/render/frame_sink.h"
#include "gui/render/headless_renderer.h"
#include "gui/render/progress_bar.h"
#include "agents/scene/document.h"
#include "gui/scene_viewer_model.h"
#include "gui/viewer_app.h"

namespace gp::cli {

namespace {

struct ViewOptions {
  CommonOptions common;
  std::string scene;
  std::string size = "1280x800";
  gui::ViewerOptions viewer;
  double autosaveSeconds = 60;  // s, 0: off
  bool recover = false;         // restore the recovery copy without asking
  std::string competence;       // the active competence file
  bool designer = false;        // open the competence designer at start
  bool invokeDialog = false;    // open the invoke dialog at start (needs --competence)
  std::string dump;             // on closing, the per-frame dump of what the window computed
};

int preview(const RenderSource& src, const ViewOptions& o, const std::string& why) {
  const double seconds = 3.0;
  const int frames = std::max(1, std::min(src.frameCount, int(seconds * src.fps)));
  std::string out = o.common.out.empty() ? "geppetto_preview.mp4" : o.common.out;
  std::cout << "geppetto view: " << why << "; rendering a " << frames << "-frame preview headlessly instead\n";
  const glm::ivec2 size(640, 360);
  render::HeadlessRenderer renderer(size.x, size.y, 4);
  std::unique_ptr<render::FrameSink> sink;
  try {
    sink = render::openFrameSink(out, size.x, size.y, src.fps);
  } catch (const Error&) {
    // No ffmpeg, or the working directory is not writable: PNGs in the temporary directory.
    out = (std::filesystem::temp_directory_path() / "geppetto_preview/").string();
    sink = render::openFrameSink(out, size.x, size.y, src.fps);
  }
  render::ProgressBar bar("preview", frames);
  for (int f = 0; f < frames; ++f) {
    render::DemoFrame content = buildRenderScene(src, f);
    content.scene.camera = render::chooseCamera(o.viewer.camera, content.cameras, content.scene.camera);
    sink->write(renderer.render(content.scene));
    bar.update(f + 1);
  }
  sink->close();
  bar.finish();
  std::cout << "geppetto view: wrote the preview to " << std::filesystem::absolute(sink->description()).string() << "\n";
  return kOk;
}

int runView(ViewOptions o) {
  // No scene named: the default scene (the street), as `geppetto` with no arguments promises.
  if (o.scene.empty()) o.scene = std::string(GEPPETTO_SOURCE_DIR) + "/assets/scenes/street.json";
  if (o.scene == "demo") o.scene.clear();
  // A scene file opens as a Document (the scene, its sidecar of edits, undo); the preview and the
  // window draw its Simulation through the same RenderSource code as `geppetto render`.
  std::unique_ptr<Document> doc;
  RenderSource src;
  if (o.scene.empty()) {
    src = openRenderSource("");
  } else {
    doc = Document::open(o.scene);
    if (o.recover) {
      if (!Document::hasRecovery(o.scene)) {
        std::cerr << "geppetto view: --recover: there is no recovery copy of " << o.scene << " (" << Document::recoveryPath(o.scene) << ")\n";
        return kUsage;
      }
      doc->restoreRecovery();
    }
    src = renderSourceFor(doc->sim(), o.scene);
  }
  const glm::ivec2 size = parseSize(o.size);
  o.viewer.width = size.x;
  o.viewer.height = size.y;
  if (!o.common.frames.empty()) o.viewer.startFrame = parseFrames(o.common.frames, src.frameCount).first;
  if (!gui::displayNamed()) return preview(src, o, "there is no display (DISPLAY is not set)");
  if (o.scene.empty()) {
    // The built-in demo has no Document to edit: draw it read-only.
    struct DemoModel : gui::ViewerModel {
      RenderSource src;
      std::string title() const override { return "demo scene"; }
      int frameCount() const override { return src.frameCount; }
      double framesPerSecond() const override { return src.fps; }
      void buildFrame(int frame, render::RenderScene& scene, render::CameraTargets& cameras) override {
        render::DemoFrame f = buildRenderScene(src, frame);
        scene = std::move(f.scene);
        cameras = std::move(f.cameras);
      }
    } demo;
    demo.src = src;
    try {
      return gui::runViewer(demo, o.viewer);
    } catch (const gui::DisplayUnavailable& e) {
      return preview(src, o, e.what());
    }
  }
  const std::string title = o.scene;
  gui::SceneViewerModel model(
      *doc,
      [title](Simulation& sim) -> gui::FrameDrawer {
        RenderSource s = renderSourceFor(sim, title);
        return [s](int frame, render::RenderScene& scene, render::CameraTargets& cameras) {
          render::DemoFrame f = buildRenderScene(s, frame);
          scene = std::move(f.scene);
          cameras = std::move(f.cameras);
        };
      },
      o.viewer.logEvents, o.autosaveSeconds);
  if (!o.competence.empty()) model.chooseCompetence(o.competence);
  if (o.designer) model.openDesigner();
  if (o.invokeDialog) model.openInvokeDialog();
  model.dumpOnClose(o.dump);
  try {
    return gui::runViewer(model, o.viewer);
  } catch (const gui::DisplayUnavailable& e) {
    return preview(src, o, e.what());
  }
}

}  // namespace

GP_COMMAND("view", "Open the viewer on a scene (without a display: render a short preview)",
           [](CLI::App& sub) -> std::function<int()> {
             auto o = std::make_shared<ViewOptions>();
             sub.add_option("scene", o->scene, "Scene file (default: assets/scenes/street.json; \"demo\" for the built-in demo)");
             addCommonOptions(sub, o->common, kFrames | kOut);
             sub.add_option("--camera", o->viewer.camera, "Initial camera: NAME, follow:ACTOR or face:ACTOR");
             sub.add_option("--size", o->size, "Window size WxH in pixels (default 1280x800)");
             sub.add_flag("--play", o->viewer.startPlaying, "Start playing");
             sub.add_option("--quit-after", o->viewer.quitAfterSeconds, "Close after SECONDS (scripted tests)");
             sub.add_option("--quit-after-frames", o->viewer.quitAfterFrames, "Close after N UI frames (scripted tests)");
             sub.add_option("--screenshot", o->viewer.screenshotPath, "Write the last UI frame to this PNG on closing");
             sub.add_flag("--log-events", o->viewer.logEvents, "Print widget positions and picks on stdout (for scripts)");
             sub.add_option("--autosave", o->autosaveSeconds, "Seconds between recovery copies of unsaved work (default 60; 0: off)")
                 ->check(CLI::NonNegativeNumber);
             sub.add_option("--competence", o->competence, "The active competence, e.g. motions/competences/drink.json (also the Competence menu)");
             sub.add_flag("--designer", o->designer, "Open the competence designer at start");
             sub.add_flag("--invoke-dialog", o->invokeDialog, "Open the invoke dialog at start (for the first actor and --competence)");
             sub.add_option("--dump", o->dump, "On closing, write the per-frame dump (JSON lines) of every frame as the window computed it");
             sub.add_flag("--recover", o->recover, "Restore the recovery copy left by a session that died, without asking");
             return [o] { return runView(*o); };
           });

}  // namespace gp::cli
#endif
