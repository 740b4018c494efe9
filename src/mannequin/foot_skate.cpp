#include "mannequin/foot_skate.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

FootSkateReport measureFootSkate(const MotionClip& clip, double fps) {
  const Skeleton& s = clip.skeleton();
  const int toe[2] = {s.joint(Role::LeftToe), s.joint(Role::RightToe)};
  if (toe[0] < 0 || toe[1] < 0) throw Error("measureFootSkate: the skeleton lacks toe roles");
  if (!(fps > 0) || clip.empty()) throw Error("measureFootSkate: needs a clip and a positive fps");
  const float leg = s.legLength();
  const int n = static_cast<int>(std::floor(clip.duration() * fps + 1e-3)) + 1;
  std::vector<glm::vec3> p[2];
  Pose pose;
  std::vector<RigidTransform> w;
  for (int f = 0; f < n; ++f) {
    clip.sample(clip.startTime() + static_cast<float>(f / fps), pose);
    forwardKinematics(s, pose, w);
    for (int i = 0; i < 2; ++i) p[i].push_back(w[static_cast<size_t>(toe[i])].translation);
  }
  FootSkateReport r;
  const int minLen = std::max(2, static_cast<int>(std::ceil(0.1 * fps)));
  for (int i = 0; i < 2; ++i) {
    float lowest = 1e30f;
    for (auto& q : p[i]) lowest = std::min(lowest, q.y);
    std::vector<bool> planted(static_cast<size_t>(n), false);
    for (int f = 0; f < n; ++f) {
      const int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
      const glm::vec3 d = p[i][static_cast<size_t>(b)] - p[i][static_cast<size_t>(a)];
      const float speed = b > a ? std::sqrt(d.x * d.x + d.z * d.z) * static_cast<float>(fps) / static_cast<float>(b - a) : 0.0f;
      planted[static_cast<size_t>(f)] = p[i][static_cast<size_t>(f)].y - lowest < 0.03f * leg && speed < 0.25f * leg;
    }
    for (int f = 0; f < n;) {
      if (!planted[static_cast<size_t>(f)]) {
        ++f;
        continue;
      }
      int g = f;
      while (g + 1 < n && planted[static_cast<size_t>(g + 1)]) ++g;
      if (g - f + 1 >= minLen) {
        StancePhase st{i, f, g, 0.0f};
        for (int k = f; k <= g; ++k) {
          const glm::vec3 d = p[i][static_cast<size_t>(k)] - p[i][static_cast<size_t>(f)];
          st.drift = std::max(st.drift, std::sqrt(d.x * d.x + d.z * d.z));
        }
        r.maxDrift = std::max(r.maxDrift, st.drift);
        r.stances.push_back(st);
      }
      f = g + 1;
    }
  }
  std::sort(r.stances.begin(), r.stances.end(), [](const StancePhase& a, const StancePhase& b) { return a.firstFrame < b.firstFrame; });
  return r;
}

}  // namespace gp
