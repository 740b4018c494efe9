#include "gui/render/picker.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <vector>

#include "comms/error.h"

namespace gp::render {

struct Picker::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<size_t> itemOfGeometry;  // Embree geometry id -> item index
  std::vector<uint32_t> pickIdOfGeometry;
};

Picker::Picker() : impl_(std::make_unique<Impl>()) {
  // One thread: picking is a handful of rays per click, and the machine is shared.
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw Error("picker: Embree cannot create a device");
}

Picker::~Picker() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  rtcReleaseDevice(impl_->device);
}

void Picker::build(const RenderScene& rs) {
  auto& m = *impl_;
  if (m.scene) rtcReleaseScene(m.scene);
  m.scene = rtcNewScene(m.device);
  m.itemOfGeometry.clear();
  m.pickIdOfGeometry.clear();
  triangles_ = 0;
  for (size_t i = 0; i < rs.items.size(); ++i) {
    const DrawItem& item = rs.items[i];
    if (item.pickId == 0 || !item.mesh || item.mesh->triangleCount() == 0) continue;
    const MeshData& d = item.mesh->data();
    RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), d.positions.size()));
    for (size_t k = 0; k < d.positions.size(); ++k) {
      // World space, so the hit point and distance need no transform back.
      const glm::vec3 p = glm::vec3(item.model * glm::vec4(d.positions[k], 1.0f));
      v[3 * k] = p.x;
      v[3 * k + 1] = p.y;
      v[3 * k + 2] = p.z;
    }
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(uint32_t), item.mesh->triangleCount()));
    std::copy(d.indices.begin(), d.indices.end(), idx);
    rtcCommitGeometry(g);
    const unsigned gid = rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
    if (gid >= m.itemOfGeometry.size()) {
      m.itemOfGeometry.resize(gid + 1, 0);
      m.pickIdOfGeometry.resize(gid + 1, 0);
    }
    m.itemOfGeometry[gid] = i;
    m.pickIdOfGeometry[gid] = item.pickId;
    triangles_ += item.mesh->triangleCount();
  }
  rtcCommitScene(m.scene);
}

std::optional<PickHit> Picker::intersect(const Ray& ray) const {
  const auto& m = *impl_;
  if (!m.scene) return std::nullopt;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m.scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  PickHit h;
  h.itemIndex = m.itemOfGeometry[rh.hit.geomID];
  h.pickId = m.pickIdOfGeometry[rh.hit.geomID];
  h.distance = rh.ray.tfar * glm::length(ray.direction);
  h.point = ray.origin + ray.direction * rh.ray.tfar;
  glm::vec3 n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  const float len = glm::length(n);
  h.normal = len > 0 ? n / len : glm::vec3(0, 1, 0);
  if (glm::dot(h.normal, ray.direction) > 0) h.normal = -h.normal;  // face the viewer
  return h;
}

std::optional<PickHit> Picker::pick(const Camera& c, glm::vec2 px, glm::ivec2 vp) const {
  return intersect(screenRay(c, px, vp));
}

}  // namespace gp::render
