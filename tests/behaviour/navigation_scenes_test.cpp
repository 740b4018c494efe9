// The navigation scenes of issue 6 (assets/scenes/nav_*.json), each checked over its dump the way a
// viewer would judge the animation: who deviates to which side, who speeds up or stops, whether
// anyone bumps, whether they arrive - and, in every scene, that attention came first.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "agents/body/pose_layer.h"
#include "agents/navigation/navigation_agent.h"
#include "agents/navigation/step_over.h"
#include "navigation_test_util.h"

namespace gp {
namespace {
using navtest::events;
using navtest::rootOf;

void expectAttentionFirst(const std::vector<nlohmann::json>& recs, const std::string& where) {
  for (const std::string& v : navtest::attentionFirstViolations(recs)) ADD_FAILURE() << where << ": " << v;
}

// Scene 1: a tall obstacle just left of the path: round it on the right, no bump, arrives.
TEST(NavigationScenes, TallObstacleWalkedAroundOnTheShorterSide) {
  Simulation sim(navtest::sceneFile("nav_tall_obstacle.json"));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(navtest::bumps(recs), 0);
  const auto around = events(recs, "walk_around", "anna");
  ASSERT_GE(around.size(), 1u) << "no walk_around event";
  EXPECT_EQ(around[0].event["object"], "pillar");
  // Where she passes the pillar (z = 6) she is on its right (-x), clear of its right edge (-0.25).
  float xAtPillar = 0;
  for (const auto& r : recs)
    if (rootOf(r, "anna").z >= 6.0f) {
      xAtPillar = rootOf(r, "anna").x;
      break;
    }
  EXPECT_LT(xAtPillar, -0.25f - 0.2f) << "she should pass right of the pillar";
  const glm::vec3 end = rootOf(recs.back(), "anna");
  EXPECT_NEAR(end.z, 12.0f, 0.5f);
  EXPECT_NEAR(end.x, 0.0f, 0.5f);
  EXPECT_TRUE(recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>());
  expectAttentionFirst(recs, "scene 1");
}

// Scene 3: two actors head on, over 20 seeds: both deviate, nobody bumps.
TEST(NavigationScenes, HeadOnBothDeviateWithoutBumpingOverTwentySeeds) {
  SceneDescription s = navtest::sceneFile("nav_head_on.json");
  int bothDeviated = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Simulation sim(s, SimulationOptions{.seed = seed, .sets = {}});
    const auto recs = navtest::run(sim);
    EXPECT_EQ(navtest::bumps(recs), 0) << "seed " << seed;
    float devA = 0, devB = 0;
    for (const auto& r : recs) {
      devA = std::max(devA, std::fabs(rootOf(r, "anna").x));
      devB = std::max(devB, std::fabs(rootOf(r, "bob").x));
    }
    // The walk's own sway is under 2 cm: 10 cm off the straight line is a deviation.
    if (devA > 0.1f && devB > 0.1f) ++bothDeviated;
    else ADD_FAILURE() << "seed " << seed << ": deviations " << devA << " and " << devB;
    EXPECT_NEAR(rootOf(recs.back(), "anna").z, 14.0f, 0.6f) << "seed " << seed;
    EXPECT_NEAR(rootOf(recs.back(), "bob").z, 0.0f, 0.6f) << "seed " << seed;
    expectAttentionFirst(recs, "scene 3 seed " + std::to_string(seed));
  }
  EXPECT_EQ(bothDeviated, 20);
}

// Scene 4: side on, seen early: speeds up and passes in front of the trolley.
TEST(NavigationScenes, SideOnEarlySpeedsUpAndPassesInFront) {
  Simulation sim(navtest::sceneFile("nav_side_on_early.json"));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(navtest::bumps(recs), 0);
  const auto up = events(recs, "speed_up_for", "anna");
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up[0].event["object"], "trolley");
  EXPECT_TRUE(events(recs, "stop_for", "anna").empty());
  // Faster than her normal walk while speeding, and past the trolley's line (z = 9) before it
  // reaches her path (x = 0, at t = 9 s).
  const size_t f9 = static_cast<size_t>(9.0 * 25);
  EXPECT_GT(rootOf(recs[f9], "anna").z, 9.0f + 0.8f) << "she should be across its line when it arrives";
  // Mean speeds over whole steps: while speeding (1-5 s) and after the trolley has passed (7.5-11 s).
  auto meanSpeed = [&](double t0, double t1) {
    return (rootOf(recs[static_cast<size_t>(t1 * 25)], "anna").z - rootOf(recs[static_cast<size_t>(t0 * 25)], "anna").z) / (t1 - t0);
  };
  EXPECT_GT(meanSpeed(1, 5), 1.3 * meanSpeed(7.5, 11));
  expectAttentionFirst(recs, "scene 4");
}

// Scene 5: side on, seen late: carries on, stops, watches it pass, walks on.
TEST(NavigationScenes, SideOnLateStopsTracksAndResumes) {
  Simulation sim(navtest::sceneFile("nav_side_on_late.json"));
  const auto recs = navtest::run(sim);
  EXPECT_EQ(navtest::bumps(recs), 0);
  EXPECT_TRUE(events(recs, "speed_up_for", "anna").empty());
  const auto stop = events(recs, "stop_for", "anna");
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_EQ(stop[0].event["object"], "trolley");
  const auto resume = events(recs, "resume", "anna");
  ASSERT_EQ(resume.size(), 1u);
  ASSERT_GT(resume[0].frame, stop[0].frame);
  // Standing still for part of the stop, and looking at the trolley most of the time in between.
  int still = 0, tracking = 0;
  for (int f = stop[0].frame; f < resume[0].frame; ++f) {
    const auto& a = recs[static_cast<size_t>(f)]["actors"]["anna"];
    if (a["speed"].get<double>() < 0.05) ++still;
    if (navtest::focusObject(recs[static_cast<size_t>(f)], "anna") == "trolley") ++tracking;
  }
  const int span = resume[0].frame - stop[0].frame;
  EXPECT_GT(still, 5);
  EXPECT_GT(tracking, span / 2) << "frames looking at the trolley while stopped";
  EXPECT_NEAR(rootOf(recs.back(), "anna").z, 14.0f, 0.6f);
  expectAttentionFirst(recs, "scene 5");
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// The feet seen the way the step-over planner defines its crossing (step_over.h): each foot's
// centre (the midpoint of heel and toe tip of its sole, footSolePoints) and lowest sole point, from
// the walk pose layer the navigation agent publishes, and the walk generator's planted foot.
struct FeetTrack {
  std::vector<int> planted;             // per frame: 0 left, 1 right
  std::vector<float> centreZ[2], lowY[2], lowZmin[2], lowZmax[2];
};
FeetTrack trackFeet(Simulation& sim, const std::string& actor) {
  FeetTrack t;
  const auto* nav = dynamic_cast<const NavigationAgent*>(sim.timeline().findAgent("navigation." + actor));
  const Skeleton& sk = nav->walker().cycle().skeleton();
  const Actor* a = sim.findActor(actor);
  const auto& layer = static_cast<const Comm<PoseLayer>&>(*a->bundle().child("motion").find("walk"));
  const auto& planted = static_cast<const Comm<int>&>(*a->bundle().child("walk").find("planted"));
  std::vector<RigidTransform> world;
  for (int f = 0; f < sim.timeline().length(); ++f) {
    sim.timeline().goTo(f);
    layer.ptr()->pose.worldTransforms(sk, world);
    t.planted.push_back(*planted.ptr());
    for (int k = 0; k < 2; ++k) {
      glm::vec3 q[5];
      footSolePoints(sk, world, k, q);
      t.centreZ[k].push_back(0.5f * (q[0].z + q[4].z));
      float y = 1e9f, z0 = 1e9f, z1 = -1e9f;
      for (const auto& v : q) {
        y = std::min(y, v.y);
        z0 = std::min(z0, v.z);
        z1 = std::max(z1, v.z);
      }
      t.lowY[k].push_back(y);
      t.lowZmin[k].push_back(z0);
      t.lowZmax[k].push_back(z1);
    }
  }
  return t;
}

struct Crossing {
  int frame = -1;          // first frame the foot's centre is past the obstacle's centre line
  int liftOff = -1, landing = -1;  // the foot's swing (the other foot planted), frames
  float fraction = 0;      // of the stride (centre at lift-off to centre at landing) at the centre line
  float clearance = 1e9f;  // m, lowest sole point above the top while any sole point is over the footprint
};

Crossing crossing(const FeetTrack& t, int foot, float zc, float halfDepth, float top) {
  Crossing c;
  const auto& z = t.centreZ[foot];
  for (size_t i = 1; i < z.size(); ++i)
    if (z[i] >= zc && z[i - 1] < zc) {
      c.frame = static_cast<int>(i);
      break;
    }
  if (c.frame < 0) return c;
  int a = c.frame, b = c.frame;
  while (a > 0 && t.planted[static_cast<size_t>(a - 1)] != foot) --a;
  while (b + 1 < static_cast<int>(z.size()) && t.planted[static_cast<size_t>(b + 1)] != foot) ++b;
  // Lift-off: the last frame the foot was planted; landing: the first frame it is planted again.
  c.liftOff = std::max(0, a - 1);
  c.landing = std::min(b + 1, static_cast<int>(z.size()) - 1);
  // Spatially, as the planner places the feet (step_over.h): how far the centre has come from
  // where it lifted off when it is over the centre line, over the whole stride to where it lands.
  const float z0 = z[static_cast<size_t>(c.liftOff)], z1 = z[static_cast<size_t>(c.landing)];
  c.fraction = (zc - z0) / std::max(1e-3f, z1 - z0);
  for (int f = c.liftOff; f <= c.landing; ++f) {
    const size_t k = static_cast<size_t>(f);
    if (t.lowZmax[foot][k] >= zc - halfDepth && t.lowZmin[foot][k] <= zc + halfDepth)
      c.clearance = std::min(c.clearance, t.lowY[foot][k] - top);
  }
  return c;
}

// Scene 2: the umbrella (8 cm high, 12 cm deep at z = 6) is stepped over: the thesis's clearances
// and crossing timing (lead ~80 %, trail ~35 % of its stride, 6.4.2), and the gaze of 6.4.3 -
// looked at during the two steps before the crossing, not while crossing.
TEST(NavigationScenes, UmbrellaSteppedOverWithTheThesisClearancesTimingAndGaze) {
  Simulation sim(navtest::sceneFile("nav_step_over.json"));
  const auto recs = navtest::run(sim);
  const FeetTrack feet = trackFeet(sim, "anna");
  const auto over = events(recs, "step_over", "anna");
  ASSERT_EQ(over.size(), 1u);
  EXPECT_EQ(over[0].event["object"], "umbrella");
  EXPECT_TRUE(events(recs, "walk_around", "anna").empty());
  const Crossing l = crossing(feet, 0, 6.0f, 0.06f, 0.08f), r = crossing(feet, 1, 6.0f, 0.06f, 0.08f);
  ASSERT_GE(l.frame, 0);
  ASSERT_GE(r.frame, 0);
  const Crossing& lead = l.frame < r.frame ? l : r;
  const Crossing& trail = l.frame < r.frame ? r : l;
  std::printf("lead %s clearance %.3f fraction %.2f (frames %d-%d), trail clearance %.3f fraction %.2f (frames %d-%d)\n",
              l.frame < r.frame ? "left" : "right", lead.clearance, lead.fraction, lead.liftOff, lead.landing,
              trail.clearance, trail.fraction, trail.liftOff, trail.landing);
  EXPECT_GE(lead.clearance, 0.10f);
  EXPECT_LE(lead.clearance, 0.25f);
  EXPECT_GE(trail.clearance, 0.35f);
  EXPECT_LE(trail.clearance, 0.65f);
  EXPECT_NEAR(lead.fraction, 0.80f, 0.10f);
  EXPECT_NEAR(trail.fraction, 0.35f, 0.10f);
  // Gaze: at least one frame on the umbrella in the two steps before the lead foot lifts off; none
  // after the crossing has started (the first frame the lead foot is not planted, liftOff + 1, is
  // when the purge is sent; requests are served on the next frame) until the trail foot has crossed.
  const int step = static_cast<int>(std::lround(25 * 0.5));
  int before = 0, during = 0;
  for (int f = std::max(0, lead.liftOff - 2 * step); f < lead.liftOff; ++f)
    before += navtest::focusObject(recs[static_cast<size_t>(f)], "anna") == "umbrella";
  for (int f = lead.liftOff + 2; f <= trail.frame; ++f) during += navtest::focusObject(recs[static_cast<size_t>(f)], "anna") == "umbrella";
  std::printf("frames on the umbrella: %d in the two steps before, %d while crossing\n", before, during);
  EXPECT_GT(before, 0) << "no look at the umbrella in the two steps before crossing";
  EXPECT_EQ(during, 0) << "looking at the umbrella while crossing";
  EXPECT_NEAR(rootOf(recs.back(), "anna").z, 12.0f, 0.6f);
  expectAttentionFirst(recs, "scene 2");
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// Scene 8: the flat of Figures 6.26-6.27. Without help the reactive agents cannot find the doorway
// (she bumps or does not arrive); with the hand-placed point, and with the planner alone, she
// arrives without a bump.
struct FlatRun {
  int bumps = 0;
  bool arrived = false;
  float missBy = 0;
};
FlatRun flat(const char* file) {
  Simulation sim(navtest::sceneFile(file));
  const auto recs = navtest::run(sim);
  FlatRun r;
  r.bumps = navtest::bumps(recs, "anna");
  r.arrived = recs.back()["actors"]["anna"]["walk"]["arrived"].get<bool>();
  const glm::vec3 e = rootOf(recs.back(), "anna");
  r.missBy = std::hypot(e.x + 2.9f, e.z - 7.7f);
  return r;
}

TEST(NavigationScenes, FlatFailsAloneAndSucceedsWithThePlanner) {
  const FlatRun alone = flat("nav_flat.json"), planned = flat("nav_flat_planner.json");
  EXPECT_TRUE(alone.bumps > 0 || !alone.arrived || alone.missBy > 0.6f) << "the reactive agents alone should fail";
  EXPECT_EQ(planned.bumps, 0);
  EXPECT_TRUE(planned.arrived);
  EXPECT_LT(planned.missBy, 0.6f);
  std::printf("flat: alone %d bumps, arrived %d; planner %d bumps, %.2f m from the goal\n", alone.bumps, alone.arrived,
              planned.bumps, planned.missBy);
}

// NOT YET PASSING (disabled, issue 6 scene 8): with the hand-placed point at the doorway the
// Kochanek-Bartels curve through it bulges towards the door frame and the reactive detours that
// follow bump the east wall (3 bumps and no arrival measured at commit time, with the 1.6 m opening). Needs the detour points checked
// against the other static obstacles (or a tension near 1 through hand-placed points).
TEST(NavigationScenes, FlatSucceedsWithTheHandPlacedPoint) {
  const FlatRun point = flat("nav_flat_waypoint.json");
  EXPECT_EQ(point.bumps, 0);
  EXPECT_TRUE(point.arrived);
  EXPECT_LT(point.missBy, 0.6f);
}

}  // namespace
}  // namespace gp
