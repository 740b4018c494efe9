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

// Each contact moved by 20 cm from where the motion has it (a primary contact of a catch or a drink
// is then still within reach, so the adapted motion is the one a user sees).
std::vector<glm::vec3> movedContacts(const gp::PreparedCompetence& prep) {
  std::vector<glm::vec3> moved;
  for (const auto& c : prep.competence.contacts) moved.push_back(c.position + glm::vec3(0.12f, 0.08f, 0.14f));
  return moved;
}

// Table 7.1 "motion (playback only), per frame": sampling the competence's clip.
void BM_PlainPlayback(benchmark::State& state, const char* file) {
  auto prep = gp::loadPreparedCompetence(repo(file));
  gp::Pose pose;
  double t = 0;
  const double length = prep->clip->duration();
  for (auto _ : state) {
    prep->clip->sample(static_cast<float>(t), pose);
    benchmark::DoNotOptimize(pose.rotation.data());
    t = t > length ? 0 : t + 1.0 / 30;
  }
}
BENCHMARK_CAPTURE(BM_PlainPlayback, catch, "motions/competences/catch.json");
BENCHMARK_CAPTURE(BM_PlainPlayback, drink, "motions/competences/drink.json");

// Table 7.1 "competence, per frame": the clip adapted to moved contacts and blended in as the action
// layer; its overhead over playback is the difference of the two rows.
void BM_CompetenceFrame(benchmark::State& state, const char* file) {
  auto prep = gp::loadPreparedCompetence(repo(file));
  const gp::Skeleton s = gp::Skeleton::mannequin();
  const std::vector<glm::vec3> moved = movedContacts(*prep);
  gp::Pose pose, base = gp::Pose::rest(s);
  std::vector<gp::RigidTransform> joints;
  double t = 0;
  const double length = prep->clip->duration();
  for (auto _ : state) {
    prep->adapter->adapt(t, moved, pose, joints);
    gp::PoseLayer l{gp::BodyPose::fromPose(pose, gp::RigidTransform{}), 1.0f};
    gp::Pose out = base;
    gp::RigidTransform root;
    gp::blendPoseLayer(s, l, out, root);
    benchmark::DoNotOptimize(out.rotation.data());
    t = t > length ? 0 : t + 1.0 / 30;
  }
}
BENCHMARK_CAPTURE(BM_CompetenceFrame, catch, "motions/competences/catch.json");
BENCHMARK_CAPTURE(BM_CompetenceFrame, drink, "motions/competences/drink.json");

// Table 7.1 "preprocessing": everything a competence does when it starts (the entry and exit times
// of windowed contact points, the shelf's two) plus its first adapted frame.
void BM_CompetenceStart(benchmark::State& state, const char* file) {
  auto prep = gp::loadPreparedCompetence(repo(file));
  const std::vector<glm::vec3> moved = movedContacts(*prep);
  gp::Pose pose;
  std::vector<gp::RigidTransform> joints;
  for (auto _ : state) {
    gp::MotionAdapter a(prep->clip, prep->competence);
    a.adapt(0.0, moved, pose, joints);
    benchmark::DoNotOptimize(pose.rotation.data());
  }
}
BENCHMARK_CAPTURE(BM_CompetenceStart, catch, "motions/competences/catch.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CompetenceStart, shelf, "motions/competences/shelf.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CompetenceStart, drink, "motions/competences/drink.json")->Unit(benchmark::kMicrosecond);

}  // namespace
