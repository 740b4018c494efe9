#include "agents/body/scene_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "comms/error.h"
#include "mannequin/body_mesh.h"
#include "mannequin/body_pose.h"
#include "mannequin/bvh.h"

namespace gp {

namespace {

const Comm<BodyPose>& poseComm(Simulation& sim, const std::string& id) {
  const Actor* a = sim.findActor(id);
  if (!a) {
    std::string ids;
    for (const auto& b : sim.actors()) ids += (ids.empty() ? "" : ", ") + b->id();
    throw Error("no actor '" + id + "' in the scene (actors: " + (ids.empty() ? "none" : ids) + ")");
  }
  const CommBundle* b = a->bundle().findChild("body");
  const CommBase* c = b ? b->find("pose") : nullptr;
  if (!c || c->type() != typeid(BodyPose)) throw Error("actor '" + id + "' has no mannequin pose (actors." + id + ".body.pose)");
  return *static_cast<const Comm<BodyPose>*>(c);
}

void checkRange(const Simulation& sim, int first, int last) {
  if (first < 0 || last < first || last >= sim.scene().frames)
    throw Error("export: frames " + std::to_string(first) + ".." + std::to_string(last) + " are outside the scene's 0.." +
                std::to_string(sim.scene().frames - 1));
}

// World pose: the global root transform folded into the pelvis (the BVH root).
Pose worldPose(const Skeleton& m, const BodyPose& bp) {
  Pose p = bp.toPose(m);
  p.translation[0] = bp.root.apply(bp.pelvis);
  p.rotation[0] = glm::normalize(bp.root.rotation * bp.rotation[0]);
  return p;
}

// ---- glTF building ----

struct GltfBuilder {
  tinygltf::Model m;
  std::map<std::array<float, 3>, int> materials;

  GltfBuilder() {
    m.asset.version = "2.0";
    m.asset.generator = "geppetto export";
    m.buffers.emplace_back();
  }
  std::vector<unsigned char>& data() { return m.buffers[0].data; }

  int view(const void* bytes, size_t n, int target) {
    auto& d = data();
    while (d.size() % 4) d.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = d.size();
    v.byteLength = n;
    v.target = target;
    const auto* b = static_cast<const unsigned char*>(bytes);
    d.insert(d.end(), b, b + n);
    m.bufferViews.push_back(v);
    return static_cast<int>(m.bufferViews.size()) - 1;
  }
  // Float data with `comps` components per element (1, 3 or 4); min/max per component if asked.
  int floats(const std::vector<float>& v, int comps, int target, bool minMax) {
    tinygltf::Accessor a;
    a.bufferView = view(v.data(), v.size() * sizeof(float), target);
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.count = v.size() / static_cast<size_t>(comps);
    a.type = comps == 1 ? TINYGLTF_TYPE_SCALAR : comps == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
    if (minMax) {
      a.minValues.assign(static_cast<size_t>(comps), std::numeric_limits<double>::infinity());
      a.maxValues.assign(static_cast<size_t>(comps), -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < v.size(); ++i) {
        const size_t c = i % static_cast<size_t>(comps);
        a.minValues[c] = std::min(a.minValues[c], static_cast<double>(v[i]));
        a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(v[i]));
      }
    }
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size()) - 1;
  }
  int indices(const std::vector<uint32_t>& idx) {
    tinygltf::Accessor a;
    a.bufferView = view(idx.data(), idx.size() * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.byteOffset = 0;
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.count = idx.size();
    a.type = TINYGLTF_TYPE_SCALAR;
    m.accessors.push_back(a);
    return static_cast<int>(m.accessors.size()) - 1;
  }
  int material(glm::vec3 c) {
    const std::array<float, 3> key{c.r, c.g, c.b};
    if (auto it = materials.find(key); it != materials.end()) return it->second;
    tinygltf::Material mat;
    char name[64];
    std::snprintf(name, sizeof name, "colour_%.3f_%.3f_%.3f", c.r, c.g, c.b);
    mat.name = name;
    mat.pbrMetallicRoughness.baseColorFactor = {std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f), std::clamp(c.b, 0.0f, 1.0f), 1.0};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    m.materials.push_back(mat);
    return materials[key] = static_cast<int>(m.materials.size()) - 1;
  }
  // One triangle-list primitive; normals are renormalised (the validator requires unit normals).
  tinygltf::Primitive primitive(const std::vector<glm::vec3>& pos, const std::vector<glm::vec3>& nrm, const std::vector<uint32_t>& idx,
                                glm::vec3 colour) {
    std::vector<float> p, n;
    p.reserve(pos.size() * 3);
    n.reserve(pos.size() * 3);
    for (size_t i = 0; i < pos.size(); ++i) {
      p.insert(p.end(), {pos[i].x, pos[i].y, pos[i].z});
      glm::vec3 v = i < nrm.size() ? nrm[i] : glm::vec3(0, 1, 0);
      const float l = glm::length(v);
      v = l > 1e-6f ? v / l : glm::vec3(0, 1, 0);
      n.insert(n.end(), {v.x, v.y, v.z});
    }
    tinygltf::Primitive pr;
    pr.attributes["POSITION"] = floats(p, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    pr.attributes["NORMAL"] = floats(n, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    pr.indices = indices(idx);
    pr.material = material(colour);
    pr.mode = TINYGLTF_MODE_TRIANGLES;
    return pr;
  }
  int node(std::string name, int mesh = -1) {
    tinygltf::Node n;
    n.name = std::move(name);
    n.mesh = mesh;
    m.nodes.push_back(n);
    return static_cast<int>(m.nodes.size()) - 1;
  }
};

// A node's translation or rotation over the exported frames.
struct Track {
  int node = -1;
  bool rotation = false;
  std::vector<glm::vec4> values;  // xyz (translation) or xyzw (rotation) per frame
};

void addQuat(Track& t, glm::quat q) {
  q = glm::normalize(q);
  glm::vec4 v(q.x, q.y, q.z, q.w);
  // Keep consecutive keys in one hemisphere so LINEAR (slerp) keys never take the long way.
  if (!t.values.empty() && glm::dot(v, t.values.back()) < 0) v = -v;
  t.values.push_back(v);
}

}  // namespace

std::vector<Pose> actorWorldPoses(Simulation& sim, const std::string& id, int first, int last) {
  const Comm<BodyPose>& pc = poseComm(sim, id);
  checkRange(sim, first, last);
  const Skeleton m = Skeleton::mannequin();
  std::vector<Pose> out;
  out.reserve(static_cast<size_t>(last - first + 1));
  for (int f = first; f <= last; ++f) {
    sim.timeline().goTo(f);
    out.push_back(worldPose(m, *pc.ptr()));
  }
  return out;
}

std::string actorBvh(Simulation& sim, const std::string& id, int first, int last) {
  const std::vector<Pose> frames = actorWorldPoses(sim, id, first, last);
  return writeBvh(Skeleton::mannequin(), frames, 1.0 / sim.scene().fps);
}

void saveActorBvh(Simulation& sim, const std::string& id, const std::string& path, int first, int last) {
  const std::vector<Pose> frames = actorWorldPoses(sim, id, first, last);
  saveBvhFrames(path, Skeleton::mannequin(), frames, 1.0 / sim.scene().fps);
}

tinygltf::Model sceneGltf(Simulation& sim, const GltfExportOptions& o) {
  const int first = o.first;
  const int last = o.last < 0 ? sim.scene().frames - 1 : o.last;
  checkRange(sim, first, last);
  const Skeleton skel = Skeleton::mannequin();
  GltfBuilder b;
  tinygltf::Scene scene;
  scene.name = sim.scene().description.empty() ? "geppetto scene" : sim.scene().description.substr(0, 200);

  // The body: one mesh per joint holding the parts that follow it, shared by every mannequin.
  std::vector<int> jointMesh(static_cast<size_t>(skel.size()), -1);
  {
    const std::vector<BodyPart> parts = buildBodyMesh(skel, BodyColours{}, std::clamp(o.segments, 8, 64));
    for (int j = 0; j < skel.size(); ++j) {
      tinygltf::Mesh mesh;
      mesh.name = "mannequin_" + skel[j].name;
      for (const BodyPart& p : parts)
        if (p.joint == j && !p.indices.empty()) mesh.primitives.push_back(b.primitive(p.positions, p.normals, p.indices, p.colour));
      if (mesh.primitives.empty()) continue;
      b.m.meshes.push_back(mesh);
      jointMesh[static_cast<size_t>(j)] = static_cast<int>(b.m.meshes.size()) - 1;
    }
  }

  std::vector<Track> tracks;
  // Actors: a root node, then the joints in skeleton order (parents first).
  struct ActorNodes {
    const Comm<BodyPose>* pose;
    int root;
    std::vector<int> joints;
    size_t track0;  // first of: root T, root R, pelvis T, then one R per joint
  };
  std::vector<ActorNodes> actors;
  for (const auto& a : sim.actors()) {
    ActorNodes an{&poseComm(sim, a->id()), b.node(a->id()), {}, tracks.size()};
    scene.nodes.push_back(an.root);
    for (int j = 0; j < skel.size(); ++j) {
      const int n = b.node(a->id() + ":" + skel[j].name, jointMesh[static_cast<size_t>(j)]);
      an.joints.push_back(n);
      const int parent = skel[j].parent < 0 ? an.root : an.joints[static_cast<size_t>(skel[j].parent)];
      b.m.nodes[static_cast<size_t>(parent)].children.push_back(n);
    }
    tracks.push_back({an.root, false, {}});
    tracks.push_back({an.root, true, {}});
    tracks.push_back({an.joints[0], false, {}});
    for (int j = 0; j < skel.size(); ++j) tracks.push_back({an.joints[static_cast<size_t>(j)], true, {}});
    actors.push_back(std::move(an));
  }
  // Objects (not the actors' body cylinders: the mannequins stand for them).
  struct ObjectNodes {
    const PhysicalObject* object;
    int node;
    size_t track0;
  };
  std::vector<ObjectNodes> objects;
  // Objects share a glTF mesh when they share both the mesh and the colour.
  std::map<std::pair<const MeshData*, std::array<float, 3>>, int> objectMesh;
  for (const PhysicalObject* obj : sim.world().all()) {
    if (*obj->person.ptr()) continue;
    const glm::vec3 col = obj->colour();
    int& mi = objectMesh[{obj->mesh().get(), {col.r, col.g, col.b}}];
    if (!mi) {
      tinygltf::Mesh mesh;
      mesh.name = obj->id();
      mesh.primitives.push_back(b.primitive(obj->mesh()->positions, obj->mesh()->normals, obj->mesh()->indices, obj->colour()));
      b.m.meshes.push_back(mesh);
      mi = static_cast<int>(b.m.meshes.size());  // stored +1 so 0 means "not yet"
    }
    ObjectNodes on{obj, b.node(obj->id(), mi - 1), tracks.size()};
    scene.nodes.push_back(on.node);
    tracks.push_back({on.node, false, {}});
    tracks.push_back({on.node, true, {}});
    objects.push_back(on);
  }

  // Sample every frame once.
  for (int f = first; f <= last; ++f) {
    sim.timeline().goTo(f);
    for (const ActorNodes& an : actors) {
      const BodyPose& p = *an.pose->ptr();
      Track* t = &tracks[an.track0];
      t[0].values.emplace_back(p.root.translation, 0.0f);
      addQuat(t[1], p.root.rotation);
      t[2].values.emplace_back(p.pelvis, 0.0f);
      for (int j = 0; j < skel.size(); ++j) addQuat(t[3 + j], p.rotation[static_cast<size_t>(j)]);
    }
    for (const ObjectNodes& on : objects) {
      tracks[on.track0].values.emplace_back(*on.object->position.ptr(), 0.0f);
      addQuat(tracks[on.track0 + 1], *on.object->orientation.ptr());
    }
  }
  // Joint translations that never move are their offsets.
  for (const ActorNodes& an : actors)
    for (int j = 1; j < skel.size(); ++j) {
      const glm::vec3 off = skel[j].offset;
      b.m.nodes[static_cast<size_t>(an.joints[static_cast<size_t>(j)])].translation = {off.x, off.y, off.z};
    }

  // What does not change becomes the node's own value; what changes gets a channel.
  tinygltf::Animation anim;
  anim.name = "scene";
  int timeAccessor = -1;
  for (const Track& t : tracks) {
    const glm::vec4 v0 = t.values.front();
    bool moves = false;
    for (const glm::vec4& v : t.values)
      if (glm::any(glm::greaterThan(glm::abs(v - v0), glm::vec4(1e-7f)))) moves = true;
    tinygltf::Node& n = b.m.nodes[static_cast<size_t>(t.node)];
    if (t.rotation) n.rotation = {v0.x, v0.y, v0.z, v0.w};
    else n.translation = {v0.x, v0.y, v0.z};
    if (!moves || t.values.size() < 2) continue;
    if (timeAccessor < 0) {
      std::vector<float> times;
      for (int f = first; f <= last; ++f) times.push_back(static_cast<float>((f - first) / sim.scene().fps));
      timeAccessor = b.floats(times, 1, 0, true);  // min/max: the spec requires them on inputs
    }
    std::vector<float> out;
    const int comps = t.rotation ? 4 : 3;
    for (const glm::vec4& v : t.values)
      for (int c = 0; c < comps; ++c) out.push_back(v[c]);
    tinygltf::AnimationSampler s;
    s.input = timeAccessor;
    s.output = b.floats(out, comps, 0, false);
    s.interpolation = "LINEAR";
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(anim.samplers.size()) - 1;
    c.target_node = t.node;
    c.target_path = t.rotation ? "rotation" : "translation";
    anim.channels.push_back(c);
  }
  if (!anim.channels.empty()) b.m.animations.push_back(anim);
  b.m.scenes.push_back(scene);
  b.m.defaultScene = 0;
  return std::move(b.m);
}

void saveSceneGltf(Simulation& sim, const std::string& path, const GltfExportOptions& o) {
  tinygltf::Model model = sceneGltf(sim, o);
  const bool binary = std::filesystem::path(path).extension() == ".glb";
  // Write next to the target and rename, so a failed export leaves any previous file whole.
  const std::string tmp = path + ".tmp";
  tinygltf::TinyGLTF io;
  if (!io.WriteGltfSceneToFile(&model, tmp, true, true, !binary, binary)) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(path + ": cannot write the glTF file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(path + ": cannot write the glTF file (" + ec.message() + ")");
  }
}

}  // namespace gp
