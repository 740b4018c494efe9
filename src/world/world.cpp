#include "world/world.h"

#include <algorithm>
#include <cmath>

namespace gp {

namespace {
// The world writes an object's velocity by holding its keyed comm (see PhysicalObject): the holder
// id is the writing agent's index.
void setVelocity(PhysicalObject& o, const glm::vec3& v, uint32_t holder) {
  if (!o.velocity.held()) o.velocity.hold(holder);
  o.velocity.set(v);
}
}  // namespace

glm::vec3 Launch::initialVelocity() const {
  const double el = glm::radians(elevation), az = glm::radians(azimuth);
  return glm::vec3(static_cast<float>(speed * std::cos(el) * std::sin(az)), static_cast<float>(speed * std::sin(el)),
                   static_cast<float>(speed * std::cos(el) * std::cos(az)));
}

// Files moved objects in the grid and derives the velocity of key-following objects.
class WorldUpdate final : public Agent {
 public:
  explicit WorldUpdate(World& w) : Agent("world.update"), w_(w) {}
  Phase phase() const override { return Phase::World; }
  void advanceFrame(const FrameContext& c) override {
    auto visit = [&](PhysicalObject& o) {
      w_.frameStart_[o.index()] = *o.position.ptr();
      if (o.velocityDriven || !o.position.followsKeys()) return;
      const glm::vec3 v = o.position.keyedRatePerFrame(c.frame) * static_cast<float>(c.fps);
      if (!(v == *o.velocity.ptr())) setVelocity(o, v, index());
    };
    w_.collectMobile();
    if (c.frame == 0 || w_.sweepAll_) {
      w_.refreshIndex();
      for (auto& o : w_.objects_) visit(*o);
      w_.sweepAll_ = false;
      w_.perceivedSweep_ = true;
      return;
    }
    for (uint32_t i : w_.mobile_) {
      w_.refreshOne(i);
      visit(*w_.objects_[i]);
    }
  }
  void loadState(StateReader&) override {
    w_.refreshIndex();
    w_.sweepAll_ = true;
  }

 private:
  World& w_;
};

// Flies an object from its launch: exact projectile motion without drag, RK4 with drag.
class BallisticMotion final : public Agent {
 public:
  BallisticMotion(PhysicalObject& o, const Launch& l) : Agent("world.ballistic." + o.id()), o_(o), l_(l) {
    o.velocityDriven = true;
  }
  Phase phase() const override { return Phase::World; }
  void advanceFrame(const FrameContext& c) override {
    const double t = c.time - l_.launchTime;
    if (t < 0) {
      if (!(glm::vec3(0) == *o_.velocity.ptr())) setVelocity(o_, glm::vec3(0), index());
      return;
    }
    if (!o_.position.held()) {
      if (t > c.dt + 1e-9) return;  // the animator took it over with a key after launch
      o_.position.hold(index());
    }
    if (!o_.position.heldBy(index())) return;
    const glm::dvec3 v0 = glm::dvec3(l_.initialVelocity());
    glm::dvec3 p, v;
    if (l_.drag <= 0) {
      // Exact, and it stops where it lands (y back to the launch ground level 0).
      const double y0 = l_.from.y;
      const double disc = v0.y * v0.y + 2.0 * kGravity * std::max(0.0, y0);
      const double tLand = (v0.y + std::sqrt(disc)) / kGravity;
      const double tt = std::min(t, tLand);
      p = glm::dvec3(l_.from) + v0 * tt + glm::dvec3(0, -0.5 * kGravity * tt * tt, 0);
      v = t >= tLand ? glm::dvec3(0) : v0 + glm::dvec3(0, -kGravity * tt, 0);
    } else {
      // Integrate from the last published state (a comm, so it is restored with the frame).
      const double t0 = std::max(0.0, t - c.dt);
      p = t0 == 0 ? glm::dvec3(l_.from) : glm::dvec3(*o_.position.ptr());
      v = t0 == 0 ? v0 : glm::dvec3(*o_.velocity.ptr());
      const int steps = 8;
      const double h = (t - t0) / steps;
      auto acc = [&](const glm::dvec3& vel) { return glm::dvec3(0, -kGravity, 0) - l_.drag * glm::length(vel) * vel; };
      for (int i = 0; i < steps; ++i) {
        const glm::dvec3 k1v = acc(v), k1p = v;
        const glm::dvec3 k2v = acc(v + 0.5 * h * k1v), k2p = v + 0.5 * h * k1v;
        const glm::dvec3 k3v = acc(v + 0.5 * h * k2v), k3p = v + 0.5 * h * k2v;
        const glm::dvec3 k4v = acc(v + h * k3v), k4p = v + h * k3v;
        p += h / 6 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p);
        v += h / 6 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      }
    }
    if (p.y <= 0) {  // on the ground: it stops there
      p.y = 0;
      v = glm::dvec3(0);
    }
    o_.position.set(glm::vec3(p));
    setVelocity(o_, glm::vec3(v), index());
  }

 private:
  PhysicalObject& o_;
  Launch l_;
};

// Starts a new frame for World::perceivedCentre: the values of the objects that may have moved
// (every object's, after a sweep) are computed afresh on first read. Added after every other
// World-phase agent, so it runs last in the phase.
class PerceivedCentres final : public Agent {
 public:
  explicit PerceivedCentres(World& w) : Agent("world.perceived"), w_(w) {}
  Phase phase() const override { return Phase::World; }
  void advanceFrame(const FrameContext&) override {
    if (w_.perceivedSweep_) {
      ++w_.perceivedEpoch_;
      w_.perceivedSweep_ = false;
      return;
    }
    for (uint32_t i : w_.mobile_) w_.perceivedStamp_[i] = 0;  // never an epoch
  }

 private:
  World& w_;
};

// The velocity of objects moved by agents (held by a hand, say), by difference over the frame.
class VelocityRecord final : public Agent {
 public:
  explicit VelocityRecord(World& w) : Agent("world.velocity"), w_(w) {}
  Phase phase() const override { return Phase::Record; }
  void advanceFrame(const FrameContext& c) override {
    // Objects moved by agents are exactly those whose position is held or left, which the timeline
    // lists (including those taken hold of during this frame), in object order.
    // Collected first: writing a velocity holds its comm, which adds to the list being walked.
    moved_.clear();
    w_.timeline_.forEachOffKeys([&](CommBase& comm) {
      if (comm.ownerTag >= w_.objects_.size()) return;
      PhysicalObject& o = *w_.objects_[comm.ownerTag];
      if (&comm == &o.position && !o.velocityDriven) moved_.push_back(&o);
    });
    for (PhysicalObject* o : moved_) {
      const glm::vec3 v = (*o->position.ptr() - w_.frameStart_[o->index()]) * static_cast<float>(c.fps);
      if (!(v == *o->velocity.ptr())) setVelocity(*o, v, index());
    }
  }

 private:
  World& w_;
  std::vector<PhysicalObject*> moved_;
};

World::World(Timeline& t, float gridCell) : timeline_(t), bundle_(t.root().child("objects")), grid_(gridCell) {}
World::~World() = default;

PhysicalObject& World::addObject(const std::string& id, MeshPtr mesh, const ObjectFlags& flags, glm::vec3 colour) {
  if (byId_.count(id)) throw Error("object '" + id + "' is defined twice");
  if (agentsAdded_) throw Error("object '" + id + "': objects are added before the world's agents");
  const auto index = static_cast<uint32_t>(objects_.size());
  objects_.push_back(std::make_unique<PhysicalObject>(bundle_.child(id), id, index, std::move(mesh), flags, colour));
  PhysicalObject* o = objects_.back().get();
  byId_.emplace(id, index);
  all_.push_back(o);
  if (flags.person) people_.push_back(o);
  if (flags.moving) moving_.push_back(o);
  if (flags.avoid) avoid_.push_back(o);
  if (flags.occluding) occluding_.push_back(o);
  filed_.push_back(glm::vec3(NAN));
  frameStart_.push_back(glm::vec3(0));
  perceived_.push_back(glm::vec3(NAN));
  perceivedStamp_.push_back(0);
  mobileStamp_.push_back(0);
  // Ties the comms whose holding makes the object move back to it (CommBase::ownerTag).
  o->position.ownerTag = index;
  o->orientation.ownerTag = index;
  return *o;
}

void World::addBallistic(PhysicalObject& o, const Launch& l) {
  if (agentsAdded_) throw Error("object '" + o.id() + "': launches are added before the world's agents");
  o.velocityDriven = true;
  launches_.emplace_back(&o, l);
}

void World::addAgents() {
  if (agentsAdded_) return;
  agentsAdded_ = true;
  timeline_.add<WorldUpdate>(*this);
  for (auto& [o, l] : launches_) timeline_.add<BallisticMotion>(*o, l);
  timeline_.add<VelocityRecord>(*this);
  timeline_.add<PerceivedCentres>(*this);
}

PhysicalObject* World::find(std::string_view id) const {
  auto it = byId_.find(std::string(id));
  return it == byId_.end() ? nullptr : objects_[it->second].get();
}

void World::refreshOne(uint32_t index) {
  const PhysicalObject& o = *objects_[index];
  const glm::vec3 p = *o.position.ptr();
  glm::vec3& f = filed_[index];
  if (p == f) return;  // NaN (never filed) compares unequal
  f = p;
  const glm::vec3 c = o.centre();
  grid_.update(index, glm::vec2(c.x, c.z), o.footprintRadius());
}

void World::refreshIndex() {
  for (uint32_t i = 0; i < objects_.size(); ++i) refreshOne(i);
}

void World::collectMobile() {
  if (shapeSeen_ != timeline_.keyedShapeEpoch()) {
    keyedMobile_.clear();
    for (const auto& o : objects_)
      if (o->velocityDriven || o->position.keyedVarying() || o->orientation.keyedVarying()) keyedMobile_.push_back(o->index());
    shapeSeen_ = timeline_.keyedShapeEpoch();
  }
  ++mobileEpoch_;
  mobile_.assign(keyedMobile_.begin(), keyedMobile_.end());
  for (uint32_t i : mobile_) mobileStamp_[i] = mobileEpoch_;
  const size_t keyedCount = mobile_.size();
  timeline_.forEachOffKeys([&](CommBase& comm) {
    const uint32_t i = comm.ownerTag;
    if (i >= objects_.size() || (&comm != &objects_[i]->position && &comm != &objects_[i]->orientation)) return;
    if (mobileStamp_[i] == mobileEpoch_) return;
    mobileStamp_[i] = mobileEpoch_;
    mobile_.push_back(i);
  });
  if (mobile_.size() > keyedCount) std::sort(mobile_.begin(), mobile_.end());
}

}  // namespace gp
