// The authoring window's responsiveness (issue 8): the longest time the UI thread waits on the
// simulation in one UI frame while an edit's stale frames are recomputed in a 100-actor scene.
// Two variants of the real viewer model (SceneViewerModel, no window), side by side in one run:
//   sliced     update() computes stale frames on the UI thread within a 4 ms budget per UI frame
//              (Document::computeSlice): at least one whole frame per UI frame;
//   threaded   a worker computes them (BackgroundCompute) and draws the looked-at frame; the UI
//              thread only copies what it hands over (or draws a computed frame itself when the
//              worker is between frames).
// Each UI frame calls update() and buildFrame() as the window does, at most 60 per second; the
// drawer stands in for the renderer's scene building by reading every actor's pose comm (the
// real one also poses the mannequins' meshes). Rendering under software GL is timed by the render
// benchmarks, not here. Counters:
//   max_wait_ms   the longest single UI frame's update() + buildFrame() (target < 5 ms)
//   mean_wait_ms  their mean
//   ui_frames     UI frames until every stale frame was recomputed
//   stale_shown   UI frames that showed an older picture while the frame looked at was not ready
// GEPPETTO_BENCH_SMOKE=1 (the bench_smoke test) shortens the scene.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "agents/body/pose_layer.h"
#include "agents/scene/document.h"
#include "mannequin/body_pose.h"
#include <glm/gtc/matrix_transform.hpp>
#ifdef GEPPETTO_HAVE_GUI_MODEL
#include "gui/scene_viewer_model.h"
#endif

namespace gp {
namespace {

SceneDescription crowd(int actors, int frames) {
  SceneDescription s;
  s.frames = frames;
  s.fps = 25;
  for (int i = 0; i < 20; ++i) {
    ObjectDesc o;
    o.id = "crate" + std::to_string(i);
    o.shape.box = glm::vec3(0.5f);
    o.position = glm::vec3(float(i % 5) * 3.0f - 6.0f, 0, float(i / 5) * 3.0f - 4.0f);
    o.features["interest"] = 0.05 * i;
    s.objects.push_back(o);
  }
  for (int i = 0; i < actors; ++i) {
    ActorDesc a;
    a.id = "a" + std::to_string(i);
    a.position = glm::vec3(float(i % 10) * 1.5f - 7.5f, 0, float(i / 10) * 1.5f + 8.0f);
    a.yaw = 180;
    s.actors.push_back(a);
  }
  return s;
}

#ifdef GEPPETTO_HAVE_GUI_MODEL
// Reads what a renderer reads: every actor's pose at the frame.
gui::DrawerFactory standInDrawer() {
  return [](Simulation& sim) -> gui::FrameDrawer {
    return [&sim](int frame, render::RenderScene& scene, render::CameraTargets&) {
      sim.timeline().goTo(frame);
      scene.items.clear();
      for (const auto& a : sim.actors()) {
        const BodyPose& p = *a->bundle().child("body").get<BodyPose>("pose").ptr();
        render::DrawItem it;
        it.model = glm::translate(glm::mat4(1.0f), p.root.translation);
        scene.items.push_back(it);
      }
    };
  };
}

void BM_UiWaitWhileRecomputing(benchmark::State& st) {
  const bool threaded = st.range(0) != 0;
  const bool smoke = std::getenv("GEPPETTO_BENCH_SMOKE") != nullptr;
  Document doc(crowd(100, smoke ? 30 : 250));
  const int n = doc.scene().frames;
  while (doc.framesReady() < n) doc.computeSlice(0, 1.0);
  gui::SceneViewerModel model(doc, standInDrawer(), false, 0, threaded);
  using Clock = std::chrono::steady_clock;
  double maxWait = 0, sumWait = 0;
  long uiFrames = 0, stale = 0;
  int k = 0;
  render::RenderScene scene;
  render::CameraTargets cams;
  for (auto _ : st) {
    {
      // The animator drags a crate at frame 5 while looking at frame 5: frames 5.. are stale.
      auto l = model.simLock();
      doc.moveObject("crate3", 5, glm::vec3(float(k++ % 7), 0, 2), true);
    }
    while (model.framesReady() < n) {
      const auto t0 = Clock::now();
      model.update(5, 0.004);
      model.buildFrame(5, scene, cams);
      const double w = std::chrono::duration<double>(Clock::now() - t0).count();
      maxWait = std::max(maxWait, w);
      sumWait += w;
      ++uiFrames;
      if (model.framesReady() <= 5) ++stale;
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(16667));
    }
  }
  st.counters["max_wait_ms"] = maxWait * 1e3;
  st.counters["mean_wait_ms"] = uiFrames ? sumWait / uiFrames * 1e3 : 0;
  st.counters["ui_frames"] = static_cast<double>(uiFrames) / std::max<int64_t>(1, st.iterations());
  st.counters["stale_shown"] = static_cast<double>(stale) / std::max<int64_t>(1, st.iterations());
  st.SetLabel(threaded ? "threaded" : "sliced");
}
BENCHMARK(BM_UiWaitWhileRecomputing)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
#endif

}  // namespace
}  // namespace gp
