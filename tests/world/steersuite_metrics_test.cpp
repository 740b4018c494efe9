// SteerSuite metrics and composite01 (shared/steersuite/README.md §6) on hand-made recordings.
#include <gtest/gtest.h>

#include "comms/error.h"
#include "world/steersuite/steersuite_metrics.h"

using namespace gp::steersuite;

namespace {

// n agents, frames 0..count-1, every agent enabled from frame 1 on; pos(k, i) gives positions.
template <class F>
Trajectories record(size_t n, size_t count, double dt, F pos) {
  Trajectories t;
  t.dt = dt;
  t.radii.assign(n, 0.5f);
  for (size_t k = 0; k < count; ++k) {
    std::vector<glm::vec2> p(n);
    for (size_t i = 0; i < n; ++i) p[i] = pos(k, i);
    t.frames.push_back(p);
    t.enabled.push_back(std::vector<bool>(n, true));
  }
  return t;
}

Obstacle box(float xmin, float xmax, float zmin, float zmax) {
  Obstacle o;
  o.kind = gp::steersuite::ObstacleSpec::Box;
  o.bounds = {xmin, xmax, 0, 1, zmin, zmax};
  return o;
}

}  // namespace

TEST(SteersuiteMetrics, WorkedExampleOneAgent26MetresAt1_3) {
  // 26 m at 1.3 m/s = 20 s = 400 frames at 20 Hz after the initial frame 0.
  const double dt = 0.05;
  const Trajectories t = record(1, 401, dt, [&](size_t k, size_t) { return glm::vec2(0.0f, static_cast<float>(1.3 * dt * k)); });
  const Metrics m = computeMetrics(t, {});
  ASSERT_EQ(m.agents.size(), 1u);
  EXPECT_EQ(m.agents[0].collisions, 0);
  EXPECT_NEAR(m.agents[0].time, 20.0, 1e-9);
  EXPECT_NEAR(m.agents[0].energy, 338.0, 1e-3);
  EXPECT_NEAR(m.composite01, 358.0, 1e-3);
  EXPECT_NEAR(m.agents[0].score(), 358.0, 1e-3);
  // The energy term is a per-frame sum: at 10 Hz the same walk gives 169.
  const Trajectories t10 = record(1, 201, 0.1, [&](size_t k, size_t) { return glm::vec2(0.0f, static_cast<float>(1.3 * 0.1 * k)); });
  const Metrics m10 = computeMetrics(t10, {});
  EXPECT_NEAR(m10.agents[0].energy, 169.0, 1e-3);
  EXPECT_NEAR(m10.composite01, 189.0, 1e-3);
}

TEST(SteersuiteMetrics, NoAgentsScoresZero) {
  Trajectories t;
  t.frames.assign(3, {});
  t.enabled.assign(3, {});
  EXPECT_EQ(computeMetrics(t, {}).composite01, 0.0);
}

TEST(SteersuiteMetrics, AgentAgentEpisodesCountForEachAgent) {
  // Two agents 0.9 m apart (0.1 m overlap) for frames 10..19, apart otherwise: one episode each.
  auto gap = [](size_t k) { return (k >= 10 && k < 20) ? 0.9f : 3.0f; };
  Trajectories t = record(2, 40, 0.05, [&](size_t k, size_t i) { return glm::vec2(i ? gap(k) : 0.0f, 0.0f); });
  Metrics m = computeMetrics(t, {});
  EXPECT_EQ(m.agents[0].collisions, 1);
  EXPECT_EQ(m.agents[1].collisions, 1);
  EXPECT_NEAR(m.meanCollisions, 1.0, 1e-12);
  // Overlapping again later starts a new episode.
  auto gap2 = [](size_t k) { return ((k >= 10 && k < 20) || (k >= 30 && k < 32)) ? 0.9f : 1.5f; };
  t = record(2, 40, 0.05, [&](size_t k, size_t i) { return glm::vec2(i ? gap2(k) : 0.0f, 0.0f); });
  m = computeMetrics(t, {});
  EXPECT_EQ(m.agents[0].collisions, 2);
  EXPECT_EQ(m.agents[1].collisions, 2);
  // The collision term weighs 50 per episode in composite01.
  EXPECT_NEAR(m.composite01, 50.0 * 2 + m.meanTime + m.meanEnergy, 1e-9);
  // An overlap lasting to the end is still counted once.
  t = record(2, 40, 0.05, [&](size_t k, size_t i) { return glm::vec2(i ? (k >= 30 ? 0.5f : 3.0f) : 0.0f, 0.0f); });
  EXPECT_EQ(computeMetrics(t, {}).agents[0].collisions, 1);
}

TEST(SteersuiteMetrics, PenetrationMustExceedOneMillimetre) {
  // 0.9995 m apart: 0.5 mm penetration, not a collision; 0.998 m: 2 mm, a collision.
  Trajectories t = record(2, 5, 0.05, [&](size_t, size_t i) { return glm::vec2(i ? 0.9995f : 0.0f, 0.0f); });
  EXPECT_EQ(computeMetrics(t, {}).agents[0].collisions, 0);
  t = record(2, 5, 0.05, [&](size_t, size_t i) { return glm::vec2(i ? 0.998f : 0.0f, 0.0f); });
  EXPECT_EQ(computeMetrics(t, {}).agents[0].collisions, 1);
}

TEST(SteersuiteMetrics, ObstacleContactsAndDisabledAgents) {
  const std::vector<Obstacle> wall = {box(1.0f, 2.0f, -5.0f, 5.0f)};
  // Walking along x into the wall (centre inside it for a while) and back out: one episode.
  auto x = [](size_t k) { return k < 20 ? 0.05f * k : 0.05f * (40 - k); };
  Trajectories t = record(1, 41, 0.05, [&](size_t k, size_t) { return glm::vec2(x(k), 0.0f); });
  Metrics m = computeMetrics(t, wall);
  EXPECT_EQ(m.agents[0].collisions, 1);
  // Touching the face exactly (centre 0.5 m away) is not a collision.
  t = record(1, 10, 0.05, [&](size_t, size_t) { return glm::vec2(0.5f, 0.0f); });
  EXPECT_EQ(computeMetrics(t, wall).agents[0].collisions, 0);
  // A circle obstacle uses its own test.
  Obstacle pillar;
  pillar.kind = gp::steersuite::ObstacleSpec::Circle;
  pillar.position = {0.0f, 0.0f, 0.9f};
  pillar.radius = 0.5f;
  pillar.bounds = {-0.5f, 0.5f, 0, 1, 0.4f, 1.4f};
  t = record(1, 10, 0.05, [&](size_t, size_t) { return glm::vec2(0.0f, 0.0f); });
  EXPECT_EQ(computeMetrics(t, {pillar}).agents[0].collisions, 1);  // 0.1 m overlap
  pillar.position.z = 1.2f;  // 0.2 m apart
  pillar.bounds = {-0.5f, 0.5f, 0, 1, 0.7f, 1.7f};
  EXPECT_EQ(computeMetrics(t, {pillar}).agents[0].collisions, 0);
  // A disabled agent neither accumulates time/energy nor is collided with.
  t = record(2, 10, 0.05, [&](size_t, size_t i) { return glm::vec2(i ? 0.5f : 0.0f, 0.0f); });
  for (size_t k = 0; k < t.frames.size(); ++k) t.enabled[k][1] = false;
  m = computeMetrics(t, {});
  EXPECT_EQ(m.agents[0].collisions, 0);
  EXPECT_EQ(m.agents[1].time, 0.0);
  EXPECT_NEAR(m.agents[0].time, 9 * 0.05, 1e-12);
}

TEST(SteersuiteMetrics, InconsistentRecordingsAreErrors) {
  Trajectories t = record(2, 3, 0.05, [](size_t, size_t) { return glm::vec2(0.0f); });
  t.enabled.pop_back();
  EXPECT_THROW(computeMetrics(t, {}), gp::Error);
  t = record(2, 3, 0.0, [](size_t, size_t) { return glm::vec2(0.0f); });
  EXPECT_THROW(computeMetrics(t, {}), gp::Error);
}
