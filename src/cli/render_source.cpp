#include "cli/render_source.h"
#ifdef GEPPETTO_HAVE_GUI

#include <unordered_map>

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
  st->sim = std::make_unique<Simulation>(loadScene(scenePath));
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
