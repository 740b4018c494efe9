#include "world/world_vision.h"

namespace gp {

vision::OrientedBox orientedBoxOf(const PhysicalObject& o) {
  const glm::vec3 lo = *o.bboxMin.ptr(), hi = *o.bboxMax.ptr();
  const glm::quat q = *o.orientation.ptr();
  vision::OrientedBox b;
  b.orientation = q;
  b.position = *o.position.ptr() + q * glm::vec3((lo.x + hi.x) / 2, lo.y, (lo.z + hi.z) / 2);
  b.halfExtents = glm::max((hi - lo) * 0.5f, glm::vec3(0.001f));
  return b;
}

Visibility testVisibility(const World& w, const glm::vec3& eye, const PhysicalObject& target, const PhysicalObject* viewer) {
  const vision::OrientedBox tb = orientedBoxOf(target);
  const vision::OcclusionTarget t = vision::occlusionTargetFromBox(tb, eye);
  // Occluders can only matter inside the region from the eye to the target: a disc around its
  // middle that holds the whole rectangle.
  const glm::vec3 mid = (eye + t.position) * 0.5f;
  const glm::vec2 d(t.position.x - eye.x, t.position.z - eye.z);
  const float reach = 0.5f * glm::length(d) + t.halfWidth + 0.01f;
  std::vector<vision::OrientedBox> boxes;
  std::vector<const PhysicalObject*> owners;
  w.within(mid, reach, [&](PhysicalObject& o) {
    if (&o == &target || &o == viewer || !*o.occluding.ptr()) return;
    boxes.push_back(orientedBoxOf(o));
    owners.push_back(&o);
  });
  Visibility v;
  v.result = vision::testOcclusion(eye, t, boxes);
  v.visible = !v.result.occluded;
  if (v.result.occluder >= 0) v.occluder = owners[static_cast<size_t>(v.result.occluder)];
  return v;
}

}  // namespace gp
