// Posing one mannequin per frame: sample a clip, then IK for all four limbs to fixed targets,
// then forward kinematics (what a MannequinAgent does each frame).
#include <benchmark/benchmark.h>

#include "mannequin/ik.h"
#include "mannequin/motion_author.h"

namespace {

void BM_MannequinPoseClipPlusFourLimbIk(benchmark::State& state) {
  static const gp::AuthoredMotion walk = gp::authorWalk();
  const gp::Skeleton& s = walk.clip.skeleton();
  const gp::TwoBoneChain chains[4] = {gp::limbChain(s, gp::Limb::LeftArm), gp::limbChain(s, gp::Limb::RightArm),
                                      gp::limbChain(s, gp::Limb::LeftLeg), gp::limbChain(s, gp::Limb::RightLeg)};
  const glm::vec3 targets[4] = {{0.25f, 0.0f, 0.35f}, {-0.25f, 0.0f, 0.35f}, {0.1f, -0.88f, 0.1f}, {-0.1f, -0.88f, -0.1f}};
  gp::Pose pose;
  std::vector<gp::RigidTransform> world;
  float t = 0;
  for (auto _ : state) {
    walk.clip.sample(t, pose, gp::Playback::Loop);
    gp::forwardKinematics(s, pose, world);
    for (int l = 0; l < 4; ++l) {
      const glm::vec3 origin = pose.translation[0];
      gp::solveTwoBone(s, chains[l], pose, world, origin + targets[l]);
    }
    gp::forwardKinematics(s, pose, world);
    benchmark::DoNotOptimize(world.data());
    t += 1.0f / 30.0f;
  }
}
BENCHMARK(BM_MannequinPoseClipPlusFourLimbIk);

}  // namespace
