#include "cli/render_source.h"
#ifdef GEPPETTO_HAVE_GUI

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "agents/scene/document.h"
#include "agents/scene/overlays.h"
#include "agents/scene/simulation.h"
#include "comms/error.h"
#include "mannequin/body_mesh.h"
#include "mannequin/body_pose.h"
#include "mannequin/skeleton.h"

namespace gp::cli {

struct SceneDrawState {
  std::shared_ptr<Simulation> sim;  // owned here, or borrowed (renderSourceFor)
  std::unordered_map<const MeshData*, render::MeshPtr> meshes;  // world mesh -> GPU-side mesh
  Skeleton mannequin = Skeleton::mannequin();
  std::vector<std::pair<render::MeshPtr, BodyPart>> body;  // built once, shared by every actor
};

RenderSource openRenderSource(const std::string& scenePath) {
  RenderSource s;
  s.scenePath = scenePath;
  if (scenePath.empty()) return s;
  auto st = std::make_shared<SceneDrawState>();
  // Opened as a document so the render shows the edits the viewer saved beside the scene; the
  // Simulation pointer keeps the document alive.
  std::shared_ptr<Document> doc = Document::open(scenePath);
  st->sim = std::shared_ptr<Simulation>(doc, &doc->sim());
  for (BodyPart& part : buildBodyMesh(st->mannequin)) {
    render::MeshData md{part.positions, part.normals, part.indices};
    st->body.emplace_back(std::make_shared<render::Mesh>(std::move(md), part.name), part);
  }
  s.frameCount = st->sim->scene().frames;
  s.fps = st->sim->scene().fps;
  s.state = std::move(st);
  return s;
}

RenderSource renderSourceFor(Simulation& sim, const std::string& title) {
  RenderSource s;
  s.scenePath = title;
  auto st = std::make_shared<SceneDrawState>();
  st->sim = std::shared_ptr<Simulation>(&sim, [](Simulation*) {});
  for (BodyPart& part : buildBodyMesh(st->mannequin)) {
    render::MeshData md{part.positions, part.normals, part.indices};
    st->body.emplace_back(std::make_shared<render::Mesh>(std::move(md), part.name), part);
  }
  s.frameCount = sim.scene().frames;
  s.fps = sim.scene().fps;
  s.state = std::move(st);
  return s;
}

namespace {

// The overlays (agents/scene/overlays.h) as lines and highlights, each kind tagged so the viewer's
// View > Overlays menu and `render --overlays` can switch it.
void addOverlays(Simulation& sim, render::RenderScene& scene) {
  using render::Overlay;
  const glm::vec3 gazeC(1.0f, 0.85f, 0.1f), periC(0.55f, 0.75f, 1.0f), pathC(0.15f, 0.8f, 0.3f), footC(0.1f, 0.5f, 0.15f),
      collC(0.95f, 0.15f, 0.1f), awareC(0.95f, 0.55f, 0.1f), contactC(0.85f, 0.2f, 0.85f);
  auto centreOf = [&](int32_t i) {
    const PhysicalObject& o = sim.world().object(static_cast<uint32_t>(i));
    return o.centre();
  };
  auto valid = [&](int32_t i) { return i >= 0 && static_cast<size_t>(i) < sim.world().size(); };
  for (const ActorOverlays& o : overlaysAt(sim)) {
    if (o.gaze) {
      addPolyline(scene.lines, {o.eyes, o.focus}, gazeC, Overlay::Gaze);
      addCross(scene.lines, o.focus, 0.08f, gazeC, Overlay::Gaze, true);
    }
    if (o.periphery) {
      // The cone's edges and its far arc on the ground plane through the eyes.
      const float r = std::min(o.perceptionRadius, 12.0f);  // drawn no larger than the view needs
      const float yaw = std::atan2(o.gazeDir.x, o.gazeDir.z);
      std::vector<glm::vec3> arc{o.eyes};
      for (int i = 0; i <= 24; ++i) {
        const float a = yaw + glm::radians(o.peripheryHalfAngleDeg) * (2.0f * static_cast<float>(i) / 24.0f - 1.0f);
        arc.push_back(o.eyes + r * glm::vec3(std::sin(a), 0.0f, std::cos(a)));
      }
      arc.push_back(o.eyes);
      addPolyline(scene.lines, arc, periC, Overlay::Periphery);
    }
    for (int32_t i : o.aware)
      if (valid(i)) addCircle(scene.lines, centreOf(i) * glm::vec3(1, 0, 1) + glm::vec3(0, 0.03f, 0),
                              sim.world().object(static_cast<uint32_t>(i)).footprintRadius() + 0.1f, awareC, Overlay::Aware);
    if (o.path.size() > 1) {
      std::vector<glm::vec3> p = o.path;
      for (glm::vec3& v : p) v.y = 0.02f;
      addPolyline(scene.lines, p, pathC, Overlay::Path);
    }
    for (const glm::vec3& f : o.footfalls) addCross(scene.lines, f + glm::vec3(0, 0.02f, 0), 0.1f, footC, Overlay::Footfalls);
    for (int32_t i : o.collisions)
      if (valid(i)) addCircle(scene.lines, centreOf(i), sim.world().object(static_cast<uint32_t>(i)).footprintRadius() + 0.2f, collC,
                              Overlay::Collisions, 32, true);
    for (const glm::vec3& c : o.contacts) {
      addCross(scene.lines, c, 0.06f, contactC, Overlay::Contacts, true);
      addCircle(scene.lines, c, 0.08f, contactC, Overlay::Contacts);
    }
  }
}

}  // namespace

render::DemoFrame buildRenderScene(const RenderSource& source, int frame) {
  if (!source.state) return render::demoFrame(frame);
  SceneDrawState& st = *source.state;
  Simulation& sim = *st.sim;
  sim.timeline().goTo(frame);
  render::DemoFrame out;
  render::RenderScene& scene = out.scene;
  scene.background = glm::vec3(0.62f, 0.72f, 0.82f);
  for (const PhysicalObject* o : sim.world().all()) {
    if (*o->person.ptr()) continue;
    render::MeshPtr& m = st.meshes[o->mesh().get()];
    if (!m) m = std::make_shared<render::Mesh>(render::MeshData{o->mesh()->positions, o->mesh()->normals, o->mesh()->indices}, o->id());
    scene.items.push_back(render::DrawItem{m, o->transform(), o->colour(), false, o->index() + 1});
  }
  // Each mannequin in the pose its mannequin agent published (actors.<id>.body.pose); the rest
  // pose where its body stands if there is none.
  const Pose rest = Pose::rest(st.mannequin);
  const float hip = MannequinDims::forHeight(1.75f).hipHeight;
  std::vector<RigidTransform> joints;
  for (const auto& a : sim.actors()) {
    const glm::quat q = *a->body().orientation.ptr();
    const CommBundle* b = a->bundle().findChild("body");
    const CommBase* pc = b ? b->find("pose") : nullptr;
    if (pc && pc->hasValue() && pc->type() == typeid(BodyPose))
      static_cast<const Comm<BodyPose>*>(pc)->ptr()->worldTransforms(st.mannequin, joints);
    else
      forwardKinematics(st.mannequin, rest, joints, RigidTransform{q, *a->body().position.ptr() + glm::vec3(0, hip, 0)});
    for (const auto& [mesh, part] : st.body)
      scene.items.push_back(render::DrawItem{mesh, joints[static_cast<size_t>(part.joint)].matrix(), part.colour, false,
                                             a->body().index() + 1});
    const glm::vec3 fwd = q * glm::vec3(0, 0, 1);
    const glm::vec3 head = joints[static_cast<size_t>(st.mannequin.joint(Role::Head))].translation;
    out.cameras.actors.push_back(render::ActorFrame{a->id(), *a->body().position.ptr(), fwd, head + glm::vec3(0, 0.05f, 0), fwd});
  }
  addOverlays(sim, scene);
  for (const CameraDesc& c : sim.scene().cameras) {
    render::Camera cam;
    cam.eye = c.position;
    cam.target = c.target;
    cam.fovyDeg = static_cast<float>(c.fov_deg);
    out.cameras.cameras.push_back(render::NamedCamera{c.name, cam});
  }
  scene.camera = out.cameras.cameras.empty() ? render::Camera{} : out.cameras.cameras.front().camera;
  return out;
}

glm::ivec2 parseSize(const std::string& spec) {
  const size_t x = spec.find('x');
  auto num = [&](const std::string& t) {
    size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(t, &used);
    } catch (...) {
      used = 0;
    }
    if (t.empty() || used != t.size()) throw Error("--size: '" + spec + "' is not WxH (e.g. 640x360)");
    return v;
  };
  if (x == std::string::npos) throw Error("--size: '" + spec + "' is not WxH (e.g. 640x360)");
  const glm::ivec2 s(num(spec.substr(0, x)), num(spec.substr(x + 1)));
  if (s.x < 16 || s.y < 16 || s.x > 8192 || s.y > 8192)
    throw Error("--size: " + spec + " is outside 16..8192 pixels per side");
  return s;
}

}  // namespace gp::cli
#endif
