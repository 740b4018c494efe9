#include "world/physical_object.h"

#include <glm/gtc/matrix_transform.hpp>

namespace gp {

namespace {
CommInfo unitInterval(const std::string& doc) { return CommInfo{doc, 0.0, 1.0}; }
}  // namespace

PhysicalObject::PhysicalObject(CommBundle& b, std::string id, uint32_t index, MeshPtr mesh, const ObjectFlags& f,
                               glm::vec3 colour)
    : position(b.addKeyed<glm::vec3>("position", glm::vec3(0), {"bottom centre of the bounding box, world, m"})),
      orientation(b.addKeyed<glm::quat>("orientation", glm::quat(1, 0, 0, 0), {"orientation, world (unit quaternion)"})),
      // Keyed at zero and held by the world while it writes it, so a prop that never moves has no
      // per-frame velocity state (a still keyed comm), while a moving one's is kept every frame.
      velocity(b.addKeyed<glm::vec3>("velocity", glm::vec3(0), {"velocity, world, m/s (derived by the world)"})),
      bboxMin(b.addConst<glm::vec3>("bbox_min", mesh->bboxMin, {"bounding box minimum corner, object frame, m"})),
      bboxMax(b.addConst<glm::vec3>("bbox_max", mesh->bboxMax, {"bounding box maximum corner, object frame, m"})),
      person(b.addConst<bool>("person", f.person, {"flag: a person"})),
      moving(b.addConst<bool>("moving", f.moving, {"flag: moving or might move"})),
      avoid(b.addConst<bool>("avoid", f.avoid, {"flag: actors avoid walking into it"})),
      occluding(b.addConst<bool>("occluding", f.occluding, {"flag: occludes other objects"})),
      bundle_(b),
      id_(std::move(id)),
      index_(index),
      mesh_(std::move(mesh)),
      colour_(colour),
      features_(b.child("features")) {}

std::optional<double> PhysicalObject::feature(std::string_view name) const {
  CommBase* c = features_.find(name);
  if (!c || !c->hasValue()) return std::nullopt;
  return *static_cast<Comm<double>*>(c)->ptr();
}

void PhysicalObject::setFeature(const std::string& name, double value, int frame) {
  CommBase* c = features_.find(name);
  if (!c) c = &features_.addKeyed<double>(name, std::nullopt, unitInterval("feature value [0,1]"));
  c->setFromJson(value, frame);
}

glm::vec3 PhysicalObject::halfExtents() const { return (*bboxMax.ptr() - *bboxMin.ptr()) * 0.5f; }

glm::vec3 PhysicalObject::centre() const {
  const glm::vec3 localCentre = (*bboxMax.ptr() + *bboxMin.ptr()) * 0.5f;
  return *position.ptr() + *orientation.ptr() * localCentre;
}

float PhysicalObject::footprintRadius() const {
  const glm::vec3 lo = *bboxMin.ptr(), hi = *bboxMax.ptr();
  const float rx = std::max(std::abs(lo.x), std::abs(hi.x)), rz = std::max(std::abs(lo.z), std::abs(hi.z));
  return std::sqrt(rx * rx + rz * rz);
}

glm::mat4 PhysicalObject::transform() const {
  return glm::translate(glm::mat4(1), *position.ptr()) * glm::mat4_cast(*orientation.ptr());
}

}  // namespace gp
