// The random choices of 4.4.3-4.4.4 over many looks: glance and gaze lengths, undirected object
// choice proportional to interest (chi-square), and the look-forward and maintain-gaze-angle
// probabilities. CI size 2,000 looks; GEPPETTO_FULL=1 runs 20,000.
#include <gtest/gtest.h>

#include <cstdlib>

#include "attention_test_util.h"

namespace gp {
namespace {
using namespace attention_test;

int looksWanted() { return std::getenv("GEPPETTO_FULL") ? 20000 : 2000; }

std::string scene4(const std::string& attention, const std::array<double, 4>& interest, int frames) {
  std::string objs;
  const double xs[4] = {-4, -1.5, 1.5, 4};
  for (int i = 0; i < 4; ++i)
    objs += std::string(i ? "," : "") + R"({"id": "o)" + std::to_string(i) + R"(", "shape": {"box": [0.4, 0.6, 0.4]}, "position": [)" +
            std::to_string(xs[i]) + R"(, 1, 9], "features": {"interest": )" + std::to_string(interest[i]) + "}}";
  return R"({"format": "geppetto-scene/1", "fps": 25, "frames": )" + std::to_string(frames) +
         R"(, "seed": 5, "objects": [)" + objs + R"(], "actors": [{"id": "anna", "attention": {)" + attention + "}}]}";
}

TEST(AttentionStatistics, GlanceAndGazeLengthsHaveTheConfiguredMeanAndSd) {
  const int n = looksWanted();
  const double gm = 0.2, gsd = 0.08, zm = 0.6, zsd = 0.25;
  Simulation sim(scene(scene4(R"("look_forward": 1, "glance_at_centre": 0.5, "glance_length_mean": 0.2, "glance_length_sd": 0.08,
      "gaze_length_mean": 0.6, "gaze_length_sd": 0.25)", {0.5, 0.5, 0.5, 0.5}, static_cast<int>(n * 0.42 * 25) + 200)));
  Actor& anna = *sim.findActor("anna");
  std::vector<double> glances, gazes;
  std::vector<int> starts;
  forEachLookStart(sim, anna, 0, sim.timeline().length(), [&](int f) {
    (gazeValue<int>(anna, "look") == 1 ? glances : gazes).push_back(gazeValue<double>(anna, "look_length"));
    starts.push_back(f);
  });
  ASSERT_GE(glances.size() + gazes.size(), static_cast<size_t>(n * 0.9));
  auto meanSd = [](const std::vector<double>& v) {
    double s = 0, s2 = 0;
    for (double x : v) s += x;
    const double m = s / v.size();
    for (double x : v) s2 += (x - m) * (x - m);
    return std::pair{m, std::sqrt(s2 / (v.size() - 1))};
  };
  const auto [m1, sd1] = meanSd(glances);
  const auto [m2, sd2] = meanSd(gazes);
  EXPECT_NEAR(m1, gm, 0.1 * gm);
  EXPECT_NEAR(sd1, gsd, 0.1 * gsd);
  EXPECT_NEAR(m2, zm, 0.1 * zm);
  EXPECT_NEAR(sd2, zsd, 0.1 * zsd);
  // The looks really last that long: the mean time between look starts is the mean length
  // (plus under a frame of rounding up to whole frames).
  const double meanLen = (m1 * glances.size() + m2 * gazes.size()) / (glances.size() + gazes.size());
  const double meanGap = (starts.back() - starts.front()) / 25.0 / (starts.size() - 1);
  EXPECT_GT(meanGap, meanLen);
  EXPECT_LT(meanGap, meanLen + 0.04);
}

// Chi-square statistic of counts against expected proportions.
double chiSquare(const std::array<int, 4>& obs, const std::array<double, 4>& p) {
  int n = 0;
  for (int o : obs) n += o;
  double psum = 0;
  for (double x : p) psum += x;
  double chi = 0;
  for (int i = 0; i < 4; ++i) {
    const double e = n * p[i] / psum;
    chi += (obs[i] - e) * (obs[i] - e) / e;
  }
  return chi;
}

std::array<int, 4> objectChoices(const std::array<double, 4>& interest, int looks) {
  // One-frame looks, all around (never forward), never at a random location.
  Simulation sim(scene(scene4(R"("look_forward": 0, "random_location_probability": 0, "glance_length_mean": 0.04,
      "glance_length_sd": 0, "gaze_length_mean": 0.04, "gaze_length_sd": 0)", interest, looks + 2)));
  Actor& anna = *sim.findActor("anna");
  std::array<int, 4> counts{};
  forEachLookStart(sim, anna, 0, looks + 2, [&](int) {
    if (gazeValue<int>(anna, "look_source") != static_cast<int>(LookSource::UndirectedObject)) return;
    const std::string id = sim.world().object(static_cast<uint32_t>(gazeValue<int>(anna, "focus_object"))).id();
    ++counts[static_cast<size_t>(id[1] - '0')];
  });
  return counts;
}

TEST(AttentionStatistics, UndirectedObjectChoiceIsProportionalToInterest) {
  const std::array<double, 4> interest{0.1, 0.2, 0.3, 0.4};
  const double critical = 11.345;  // chi-square, 3 degrees of freedom, p = 0.01
  const auto counts = objectChoices(interest, looksWanted());
  EXPECT_GT(counts[0] + counts[1] + counts[2] + counts[3], looksWanted() * 9 / 10);
  EXPECT_LT(chiSquare(counts, interest), critical) << counts[0] << " " << counts[1] << " " << counts[2] << " " << counts[3];
  // The same statistic rejects a uniform choice (what the manager does when every interest is 1).
  const auto uniform = objectChoices({1, 1, 1, 1}, looksWanted());
  EXPECT_GT(chiSquare(uniform, interest), critical);
}

TEST(AttentionStatistics, LookForwardAndMaintainGazeAngleProbabilities) {
  const int n = looksWanted();
  Simulation sim(scene(scene4(R"("look_forward": 0.7, "maintain_gaze_angle": 0.4, "preferred_gaze_angle": -20, "move_eyes_probability": 1,
      "default_direction": [0, 0, 1], "random_location_probability": 0.5, "glance_length_mean": 0.04,
      "glance_length_sd": 0, "gaze_length_mean": 0.04, "gaze_length_sd": 0)", {0.5, 0.5, 0.5, 0.5}, n + 2)));
  Actor& anna = *sim.findActor("anna");
  int looks = 0, forward = 0, kept = 0, straight = 0;
  forEachLookStart(sim, anna, 0, n + 2, [&](int) {
    ++looks;
    if (gazeValue<int>(anna, "look_source") != static_cast<int>(LookSource::UndirectedForward)) return;
    ++forward;
    const double pitch = gazePitch(anna);
    if (std::abs(pitch + 20) < 2) ++kept;
    else if (std::abs(pitch) < 2) ++straight;
  });
  EXPECT_NEAR(static_cast<double>(forward) / looks, 0.7, 0.03);
  EXPECT_EQ(kept + straight, forward);
  EXPECT_NEAR(static_cast<double>(kept) / forward, 0.4, 0.03);
}

}  // namespace
}  // namespace gp
