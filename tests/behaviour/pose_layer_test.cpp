// Pose layers: an agent that wants the body somewhere else (the walk generator, a competence)
// publishes a layer and the mannequin shows it, blended by its weight, before the gaze goes on top.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "agents/body/pose_layer.h"
#include "agents/scene/simulation.h"
#include "comms/comm_bundle.h"

namespace gp {
namespace {

// Writes an `action` layer (the actor has no competence, so nothing else writes it) whose root is 1 m to +x of the standing root and turned 90 deg, with a weight
// per frame; created after the Simulation, as an agent of another family would be.
struct LayerProducer final : Agent {
  Comm<PoseLayer>& layer;
  std::vector<float> weights;
  RigidTransform target;
  LayerProducer(CommBundle& b, std::vector<float> w, RigidTransform t)
      : Agent("test.layer"), layer(b.child("motion").addContinuous<PoseLayer>("action", PoseLayer{}, {"test layer"})), weights(std::move(w)), target(t) {}
  Phase phase() const override { return Phase::Behaviour; }
  void advanceFrame(const FrameContext& ctx) override {
    PoseLayer l;
    l.pose.root = target;
    l.pose.pelvis = glm::vec3(0.0f);
    l.weight = weights[static_cast<size_t>(ctx.frame)];
    layer.set(l);
  }
};

TEST(PoseLayer, TheMannequinShowsALayerByItsWeightAndIgnoresANonFiniteOne) {
  Simulation sim(parseSceneText(R"({"format": "geppetto-scene/1", "fps": 25, "frames": 5,
    "actors": [{"id": "anna", "position": [0, 0, 0], "attention": {"keep_head_still": true, "keep_shoulders_still": true}}]})", "t.json"));
  Actor& a = *sim.findActor("anna");
  sim.timeline().goTo(0);
  const glm::vec3 standing = *a.bundle().child("body").get<glm::vec3>("pelvis").ptr();
  RigidTransform t;
  t.translation = glm::vec3(1.0f, standing.y, 0.0f);
  t.rotation = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  auto& p = sim.timeline().add<LayerProducer>(a.bundle(), std::vector<float>{0.0f, 1.0f, 0.5f, 2.0f, 1.0f}, t);
  sim.timeline().invalidateFrom(0);
  auto pelvis = [&](int f) {
    sim.timeline().goTo(f);
    return *a.bundle().child("body").get<glm::vec3>("pelvis").ptr();
  };
  auto facing = [&](int f) {  // the head's forward axis (the eyes may look elsewhere)
    sim.timeline().goTo(f);
    return *a.bundle().child("body").get<glm::quat>("head_orientation").ptr() * glm::vec3(0, 0, 1);
  };
  EXPECT_LT(glm::distance(pelvis(0), standing), 1e-5f) << "weight 0 leaves the body where it stands";
  EXPECT_NEAR(pelvis(1).x, 1.0f, 1e-4f) << "weight 1 puts the root where the layer says";
  EXPECT_GT(facing(1).x, 0.9f) << "and turns the body with it (facing +x)";
  EXPECT_NEAR(pelvis(2).x, 0.5f, 1e-4f) << "weight 0.5 goes half way";
  EXPECT_NEAR(pelvis(3).x, 1.0f, 1e-4f) << "a weight above 1 is clamped";
  // A layer with a non-finite root is ignored: nothing non-finite reaches the body comms.
  (void)p;
  p.target.translation.x = std::numeric_limits<float>::quiet_NaN();
  sim.timeline().invalidateFrom(4);
  const glm::vec3 q = pelvis(4);
  EXPECT_TRUE(std::isfinite(q.x));
  EXPECT_LT(glm::distance(q, standing), 1e-5f);
}

}  // namespace
}  // namespace gp
