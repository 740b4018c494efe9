// Competences (issue 7): the cost of starting one and its per-frame overhead over plain playback,
// side by side. Plain playback samples the clip (what MannequinAgent does for a `play`); a running
// competence samples it too, adapts it to moved contacts (falloff weights, two-bone IK), packs the
// action pose layer and the mannequin blends it in. The start cost is the only preprocessing a
// competence does - the entry and exit times of windowed contact points (here the shelf's two) -
// plus its first adapted frame; this project does it when the scene is built, so starting in the
// middle of an animation costs even less.
#include <benchmark/benchmark.h>

#include "agents/body/motion_library.h"
#include "agents/body/pose_layer.h"
#include "agents/competence/competence_agent.h"
#include "agents/competence/motion_adaptation.h"

namespace {

std::string repo(const char* p) { return std::string(GEPPETTO_SOURCE_DIR) + "/" + p; }

void BM_PlainPlayback(benchmark::State& state) {
  auto prep = gp::loadPreparedCompetence(repo("motions/competences/drink.json"));
  gp::Pose pose;
  double t = 0;
  for (auto _ : state) {
    prep->clip->sample(static_cast<float>(t), pose);
    benchmark::DoNotOptimize(pose.rotation.data());
    t = t > 5.0 ? 0 : t + 1.0 / 30;
  }
}
BENCHMARK(BM_PlainPlayback);

void BM_CompetenceFrame(benchmark::State& state) {
  auto prep = gp::loadPreparedCompetence(repo("motions/competences/drink.json"));
  const gp::Skeleton s = gp::Skeleton::mannequin();
  std::vector<glm::vec3> moved = {glm::vec3(0.25f, 1.11f, 0.15f), glm::vec3(-0.6f, 0, 1.5f)};  // the test scene's can
  gp::Pose pose, base = gp::Pose::rest(s);
  std::vector<gp::RigidTransform> joints;
  double t = 0;
  for (auto _ : state) {
    prep->adapter->adapt(t, moved, pose, joints);
    gp::PoseLayer l{gp::BodyPose::fromPose(pose, gp::RigidTransform{}), 1.0f};
    gp::Pose out = base;
    gp::RigidTransform root;
    gp::blendPoseLayer(s, l, out, root);
    benchmark::DoNotOptimize(out.rotation.data());
    t = t > 5.0 ? 0 : t + 1.0 / 30;
  }
}
BENCHMARK(BM_CompetenceFrame);

void BM_CompetenceStart(benchmark::State& state) {
  auto prep = gp::loadPreparedCompetence(repo("motions/competences/shelf.json"));
  std::vector<glm::vec3> moved = {glm::vec3(-0.4f, 0.85f, 0.3f), glm::vec3(0.36f, 0.0f, 0.48f)};
  gp::Pose pose;
  std::vector<gp::RigidTransform> joints;
  for (auto _ : state) {
    gp::MotionAdapter a(prep->clip, prep->competence);
    a.adapt(0.0, moved, pose, joints);
    benchmark::DoNotOptimize(pose.rotation.data());
  }
}
BENCHMARK(BM_CompetenceStart)->Unit(benchmark::kMicrosecond);

// The drinking competence has no windowed points: starting it is its first adapted frame.
void BM_CompetenceStartNoWindows(benchmark::State& state) {
  auto prep = gp::loadPreparedCompetence(repo("motions/competences/drink.json"));
  std::vector<glm::vec3> moved = {glm::vec3(0.25f, 1.11f, 0.15f), glm::vec3(-0.6f, 0, 1.5f)};
  gp::Pose pose;
  std::vector<gp::RigidTransform> joints;
  for (auto _ : state) {
    gp::MotionAdapter a(prep->clip, prep->competence);
    a.adapt(0.0, moved, pose, joints);
    benchmark::DoNotOptimize(pose.rotation.data());
  }
}
BENCHMARK(BM_CompetenceStartNoWindows)->Unit(benchmark::kMicrosecond);

}  // namespace
