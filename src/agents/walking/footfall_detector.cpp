#include "agents/walking/footfall_detector.h"

#include <algorithm>

namespace gp {

FootfallResult detectFootfalls(const std::vector<FootFrame>& left, const std::vector<FootFrame>& right, float dt,
                               const GroundParams& params) {
  FootfallResult r;
  const int n = static_cast<int>(std::min(left.size(), right.size()));
  if (n == 0 || !(dt > 0)) return r;
  const std::vector<FootFrame>* tr[2] = {&left, &right};
  auto foot = [&](int f, int i) {
    const auto& t = *tr[f];
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    GroundFoot g;
    g.height = t[static_cast<size_t>(i)].sole;
    g.forwardVelocity = b > a ? (t[static_cast<size_t>(b)].toe.z - t[static_cast<size_t>(a)].toe.z) / (static_cast<float>(b - a) * dt) : 0.0f;
    return g;
  };
  Ground g(params);
  // The first frame: the heuristic with the lower foot as the tie-break.
  g.reset(left[0].sole <= right[0].sole ? 0 : 1);
  g.reset(g.choose(foot(0, 0), foot(1, 0)));
  r.planted.resize(static_cast<size_t>(n));
  r.planted[0] = g.planted();
  for (int i = 1; i < n; ++i) {
    const int before = g.planted();
    const int now = g.update(foot(0, i), foot(1, i), dt);
    r.planted[static_cast<size_t>(i)] = now;
    if (now != before) r.footfalls.push_back({now, i, static_cast<float>(i) * dt});
  }
  return r;
}

FootfallResult detectFootfalls(const StraightenedWalk& walk, GroundParams params) {
  if (!(params.legLength > 0)) params.legLength = walk.legLength();
  return detectFootfalls(walk.feet(0), walk.feet(1), walk.dt(), params);
}

}  // namespace gp
