// geppetto render: frames of a scene drawn headlessly (OSMesa) to PNG frames or an mp4.
#ifdef GEPPETTO_HAVE_GUI
#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "cli/render_source.h"
#include "comms/error.h"
#include "gui/render/frame_sink.h"
#include "gui/render/headless_renderer.h"
#include "gui/render/progress_bar.h"

namespace gp::cli {

namespace {

struct RenderOptions {
  CommonOptions common;
  std::string scene;
  std::string camera;
  std::string size = "640x360";
  std::string overlays = "all";
  int samples = 4;
  bool noGrid = false;
};

int runRender(const RenderOptions& o) {
  if (o.common.out.empty()) throw Error("render: --out OUT.mp4 or --out DIR/ is required");
  const glm::ivec2 size = parseSize(o.size);
  const uint32_t overlays = render::parseOverlays(o.overlays);
  RenderSource src = openRenderSource(o.scene);
  const auto [first, last] = parseFrames(o.common.frames, src.frameCount);
  // Check the camera name on the first frame before starting ffmpeg.
  render::validateCameraSpec(o.camera, buildRenderScene(src, first).cameras);

  render::HeadlessRenderer renderer(size.x, size.y, o.samples);
  auto sink = render::openFrameSink(o.common.out, size.x, size.y, src.fps, first);
  render::ProgressBar bar("render", last - first + 1);
  for (int f = first; f <= last; ++f) {
    render::DemoFrame content = buildRenderScene(src, f);
    content.scene.camera = render::chooseCamera(o.camera, content.cameras, content.scene.camera);
    content.scene.overlays = overlays;
    if (o.noGrid) content.scene.grid = false;
    sink->write(renderer.render(content.scene));
    bar.update(f - first + 1);
  }
  sink->close();
  bar.finish();
  std::cout << "wrote " << sink->framesWritten() << " frame" << (sink->framesWritten() == 1 ? "" : "s") << " ("
            << size.x << "x" << size.y << ", " << src.fps << " fps) to " << sink->description() << "\n";
  return kOk;
}

}  // namespace

GP_COMMAND("render", "Render frames of a scene without a display, to an mp4 or a folder of PNGs",
           [](CLI::App& sub) -> std::function<int()> {
             auto o = std::make_shared<RenderOptions>();
             sub.add_option("scene", o->scene, "Scene file (omit for the built-in demo scene)");
             addCommonOptions(sub, o->common, kFrames | kOut);
             sub.add_option("--camera", o->camera,
                            "Camera: a name from the scene, follow:ACTOR or face:ACTOR (default: the scene's first)");
             sub.add_option("--size", o->size, "Picture size WxH in pixels (default 640x360)");
             sub.add_option("--overlays", o->overlays,
                            "Overlays to draw: all, none, or a list like gaze,path,footfalls (default all)");
             sub.add_option("--samples", o->samples, "Multisample anti-aliasing: 0 (off) or 2..8 (default 4)")
                 ->check(CLI::Range(0, 8));
             sub.add_flag("--no-grid", o->noGrid, "Leave out the ground grid");
             return [o] { return runRender(*o); };
           });

}  // namespace gp::cli
#endif
