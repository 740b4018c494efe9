#include "mannequin/motion_author.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "comms/error.h"
#include "mannequin/bvh.h"
#include "mannequin/eyes.h"
#include "mannequin/ik.h"
#include "mannequin/retarget.h"

namespace gp {

namespace {

// Minimum-jerk easing: zero velocity and acceleration at both ends, as in human point-to-point
// reaches.
float ease(float s) {
  s = std::clamp(s, 0.0f, 1.0f);
  return s * s * s * (10 + s * (-15 + 6 * s));
}

// A path through timed points, eased from one to the next (it rests at each point).
template <class T>
struct Path {
  std::vector<std::pair<float, T>> keys;
  T at(float t) const {
    if (t <= keys.front().first) return keys.front().second;
    for (size_t i = 0; i + 1 < keys.size(); ++i)
      if (t < keys[i + 1].first) {
        const float s = ease((t - keys[i].first) / (keys[i + 1].first - keys[i].first));
        return keys[i].second + (keys[i + 1].second - keys[i].second) * s;
      }
    return keys.back().second;
  }
};

nlohmann::json vec(glm::vec3 v) { return nlohmann::json::array({std::round(v.x * 1e4) / 1e4, std::round(v.y * 1e4) / 1e4, std::round(v.z * 1e4) / 1e4}); }

struct Author {
  Skeleton s = Skeleton::mannequin();
  float hip = mannequinHipHeight(s);
  TwoBoneChain arm[2] = {limbChain(s, Limb::LeftArm), limbChain(s, Limb::RightArm)};
  TwoBoneChain leg[2] = {limbChain(s, Limb::LeftLeg), limbChain(s, Limb::RightLeg)};
  std::vector<RigidTransform> w;
  // Root space <-> the clip's floor frame (BVH): y differs by the hip height.
  glm::vec3 toRoot(glm::vec3 floorPos) const { return floorPos - glm::vec3(0, hip, 0); }
  glm::vec3 toFloor(glm::vec3 rootPos) const { return rootPos + glm::vec3(0, hip, 0); }

  // Standing body: pelvis lowered by `drop` (m), spine+chest leaning forward `leanDeg`, torso turned
  // `twistDeg` (+left), arms hanging relaxed.
  Pose body(glm::vec3 pelvisFloor, float yawDeg, float leanDeg, float twistDeg) const {
    Pose p = Pose::rest(s);
    p.translation[0] = toRoot(pelvisFloor);
    p.rotation[0] = glm::angleAxis(glm::radians(yawDeg), glm::vec3(0, 1, 0));
    const glm::quat lean = glm::angleAxis(glm::radians(0.5f * leanDeg), glm::vec3(1, 0, 0));
    p.rotation[static_cast<size_t>(s.joint(Role::Spine))] = lean;
    p.rotation[static_cast<size_t>(s.joint(Role::Chest))] = lean;
    twistTorso(s, p, twistDeg);
    for (int side = 0; side < 2; ++side) {
      const float sx = side == 0 ? 1.0f : -1.0f;
      p.rotation[static_cast<size_t>(arm[side].upper)] = glm::angleAxis(glm::radians(6.0f * sx), glm::vec3(0, 0, 1));
      p.rotation[static_cast<size_t>(arm[side].mid)] = glm::angleAxis(glm::radians(-12.0f), glm::vec3(1, 0, 0));
    }
    return p;
  }
  // Feet on the floor with their ankles at the given floor-frame points, knees forward. A foot in
  // the air (planted[i] false) may pitch (`pitchDeg`, + = toes down) and need not reach exactly.
  bool plant(Pose& p, const glm::vec3 ankle[2], const bool planted[2] = nullptr, const float pitchDeg[2] = nullptr) {
    forwardKinematics(s, p, w);
    bool ok = true;
    for (int i = 0; i < 2; ++i) {
      const glm::vec3 A = w[static_cast<size_t>(leg[i].upper)].translation;
      const glm::vec3 fwd = w[0].rotation * glm::vec3(0, 0, 1);
      const glm::quat rot = glm::angleAxis(glm::radians(pitchDeg ? pitchDeg[i] : 0.0f), glm::vec3(1, 0, 0));
      const bool r = solveTwoBone(s, leg[i], p, w, toRoot(ankle[i]), A + glm::vec3(0, -0.4f, 0) + fwd, rot).reached;
      if (!planted || planted[i]) ok = r && ok;
    }
    return ok;
  }
  // Puts the palm point (hand frame offset `palm`) of hand `side` at `gripFloor`; pole: elbow
  // direction from the shoulder. Returns the palm point reached (floor frame).
  glm::vec3 reach(Pose& p, int side, glm::vec3 gripFloor, glm::vec3 elbowDir, glm::vec3 palm) {
    forwardKinematics(s, p, w);
    const glm::vec3 target = toRoot(gripFloor);
    glm::vec3 wrist = target;
    for (int it = 0; it < 6; ++it) {
      const glm::vec3 A = w[static_cast<size_t>(arm[side].upper)].translation;
      solveTwoBone(s, arm[side], p, w, wrist, A + elbowDir);
      const RigidTransform& h = w[static_cast<size_t>(arm[side].end)];
      wrist = target - h.rotation * palm;
    }
    forwardKinematics(s, p, w);
    return toFloor(w[static_cast<size_t>(arm[side].end)].apply(palm));
  }
  glm::vec3 palmOf(const Pose& p, int side, glm::vec3 palm) {
    forwardKinematics(s, p, w);
    return toFloor(w[static_cast<size_t>(arm[side].end)].apply(palm));
  }
  void look(Pose& p, glm::vec3 floorTarget) {
    aimHead(s, p, toRoot(floorTarget), 0.0f);
    aimEyes(s, p, toRoot(floorTarget), FixationSpace::Root);
  }
};

// Blend the arm joints of `a` towards `b` by w (relaxed -> reaching).
void blendArm(const Author& au, Pose& a, const Pose& b, int side, float wgt) {
  for (int j : {au.arm[side].upper, au.arm[side].mid, au.arm[side].end}) {
    const size_t k = static_cast<size_t>(j);
    glm::quat q = b.rotation[k];
    if (glm::dot(q, a.rotation[k]) < 0) q = -q;
    a.rotation[k] = glm::normalize(glm::slerp(a.rotation[k], q, wgt));
  }
}

nlohmann::json header(const char* name, int frames, float hip) {
  return {{"motion", name}, {"fps", kAuthoredFps}, {"frames", frames}, {"hip_height", hip}, {"contacts", nlohmann::json::array()},
          {"objects", nlohmann::json::object()}};
}

int frameCount(float duration) { return static_cast<int>(std::round(duration * kAuthoredFps)) + 1; }

}  // namespace

AuthoredMotion authorWalk() {
  Author au;
  // Gait: 1.0 s cycle (120 steps/min), 0.5 m steps, 60 % stance, 1.0 m/s. Each foot's footfalls
  // are a stride (1.0 m) apart; the right foot is half a cycle behind the left.
  const float cycle = 1.0f, stepLen = 0.5f, stance = 0.6f * cycle, speed = 2 * stepLen / cycle;
  const int steps = 7;
  const float duration = 3.5f;
  const float ankleH = 0.07f, footX = 0.09f, lift = 0.08f;
  const float leg = au.s.legLength();
  AuthoredMotion m{"walk", MotionClip(au.s), header("walk", frameCount(duration), au.hip)};
  // Footfall k of foot i at time t0_i + k*cycle, at z = z0_i + k*2*stepLen.
  const float t0[2] = {0.0f, 0.5f * cycle};
  const float midStance = 0.5f * stance;
  // The pelvis is above the stance foot at mid-stance: z_pelvis(t) = speed * (t - midStance) + z0.
  const float z0[2] = {0.0f, stepLen};
  auto footAt = [&](int i, float t, bool& planted) {
    // Index of the last footfall at or before t (footfalls before 0 exist too).
    const float u = (t - t0[i]) / cycle;
    const float k = std::floor(u);
    const float ph = (u - k) * cycle;  // time since that footfall
    const float zFall = z0[i] + k * 2 * stepLen;
    const float x = i == 0 ? footX : -footX;
    if (ph <= stance) {
      planted = true;
      return glm::vec3(x, ankleH, zFall);
    }
    planted = false;
    const float s = (ph - stance) / (cycle - stance);
    const float e = ease(s);
    // The heel rises first (toe-off), so the lift peaks early in the swing.
    return glm::vec3(x, ankleH + lift * std::sin(glm::pi<float>() * std::sqrt(s)), zFall + 2 * stepLen * e);
  };
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < steps; ++k) {
      const float plantT = t0[i] + static_cast<float>(k) * cycle;
      if (plantT > duration) break;
      m.sidecar["steps"].push_back({{"foot", i == 0 ? "left" : "right"}, {"plant", plantT}, {"lift", std::min(duration, plantT + stance)},
                                   {"position", vec(glm::vec3(i == 0 ? footX : -footX, 0.0f, z0[i] + static_cast<float>(k) * 2 * stepLen))}});
    }
  const int n = frameCount(duration);
  for (int f = 0; f < n; ++f) {
    const float t = static_cast<float>(f / kAuthoredFps);
    bool pl[2];
    const glm::vec3 ankle[2] = {footAt(0, t, pl[0]), footAt(1, t, pl[1])};
    // Phase of the left leg's cycle drives pelvis sway, twist and arm swing.
    const float phase = glm::two_pi<float>() * (t - t0[0]) / cycle;
    const float zp = speed * (t - midStance);
    // Pelvis height: as high as the planted legs allow (98 % extension), at most 1 cm below standing.
    float hipY = au.hip - 0.04f - 0.01f;
    for (int i = 0; i < 2; ++i) {
      if (!pl[i]) continue;
      const float dz = ankle[i].z - zp;
      hipY = std::min(hipY, ankleH + std::sqrt(std::max(0.0f, 0.975f * 0.975f * leg * leg - dz * dz)));
    }
    // Smooth the bounce a little towards the standing value (it is a min of two arcs).
    const glm::vec3 pelvis(0.015f * std::sin(phase), hipY + 0.04f, zp);
    Pose p = au.body(pelvis, 4.0f * std::sin(phase), 4.0f, -7.0f * std::sin(phase));
    // Arms swing opposite to their legs: the left arm forward when the right leg is.
    for (int side = 0; side < 2; ++side) {
      const float sw = (side == 0 ? -1.0f : 1.0f) * 18.0f * std::sin(phase);
      const size_t up = static_cast<size_t>(au.arm[side].upper), mid = static_cast<size_t>(au.arm[side].mid);
      p.rotation[up] = glm::normalize(glm::angleAxis(glm::radians(-sw), glm::vec3(1, 0, 0)) * p.rotation[up]);
      p.rotation[mid] = glm::angleAxis(glm::radians(-15.0f - 10.0f * std::max(0.0f, sw / 18.0f)), glm::vec3(1, 0, 0));
    }
    // A swinging foot leaves toes-down (toe-off) and lands flat.
    float pitch[2];
    for (int i = 0; i < 2; ++i) {
      const float u = (t - t0[i]) / cycle, ph = (u - std::floor(u)) * cycle;
      const float sw = pl[i] ? 1.0f : (ph - stance) / (cycle - stance);
      pitch[i] = 25.0f * (1 - sw) * (1 - sw) * (pl[i] ? 0.0f : 1.0f);
    }
    if (!au.plant(p, ankle, pl, pitch)) throw Error("authorWalk: frame " + std::to_string(f) + " has a planted foot out of reach");
    au.look(p, glm::vec3(0, 1.6f, zp + 6.0f));
    m.clip.addKey(t, std::move(p));
  }
  m.sidecar["speed"] = speed;
  m.sidecar["step_length"] = stepLen;
  m.sidecar["cycle"] = cycle;
  return m;
}

AuthoredMotion authorDrink() {
  Author au;
  const float duration = 5.4f;
  AuthoredMotion m{"drink", MotionClip(au.s), header("drink", frameCount(duration), au.hip)};
  const glm::vec3 ankle[2] = {{0.09f, 0.07f, 0.0f}, {-0.09f, 0.07f, 0.0f}};
  const glm::vec3 palm(-0.02f, -0.085f, 0.0f);  // left palm centre in the hand frame (palm faces the body)
  const glm::vec3 can(0.25f, 0.95f, 0.36f);     // can centre on a counter at the front left (floor frame)
  const glm::vec3 mouth(0.02f, 1.53f, 0.17f);   // can centre while drinking, just before the mouth
  const float tGrasp = 1.3f, tMouth = 2.3f, tDrinkEnd = 3.3f, tPut = 4.2f, tBack = 5.0f;
  Path<float> wgt{{{0.4f, 0.0f}, {tGrasp, 1.0f}, {tPut, 1.0f}, {tBack, 0.0f}}};
  Path<glm::vec3> grip{{{0.4f, can + glm::vec3(0.05f, 0.05f, -0.2f)}, {tGrasp, can}, {tGrasp + 0.15f, can}, {tMouth, mouth}, {tDrinkEnd, mouth}, {tPut - 0.1f, can}, {tBack, can}}};
  Path<float> lean{{{0.4f, 0.0f}, {tGrasp, 10.0f}, {tMouth, -4.0f}, {tDrinkEnd, -4.0f}, {tPut, 10.0f}, {tBack, 0.0f}}};
  Path<float> twist{{{0.4f, 0.0f}, {tGrasp, 15.0f}, {tMouth, 5.0f}, {tDrinkEnd, 5.0f}, {tPut, 15.0f}, {tBack, 0.0f}}};
  Path<float> tilt{{{tMouth - 0.2f, 0.0f}, {tMouth + 0.3f, -18.0f}, {tDrinkEnd - 0.2f, -18.0f}, {tDrinkEnd + 0.2f, 0.0f}}};
  const int n = frameCount(duration);
  glm::vec3 held = can;
  for (int f = 0; f < n; ++f) {
    const float t = static_cast<float>(f / kAuthoredFps);
    Pose p = au.body(glm::vec3(0, au.hip - 0.01f, 0), 0, lean.at(t), twist.at(t));
    if (!au.plant(p, ankle)) throw Error("authorDrink: a foot is out of reach");
    Pose r = p;
    au.reach(r, 0, grip.at(t), glm::vec3(0.25f, -0.35f, -0.05f), palm);
    blendArm(au, p, r, 0, wgt.at(t));
    const bool holding = t >= tGrasp - 1e-4f && t <= tPut + 1e-4f;
    if (holding) held = au.palmOf(p, 0, palm);
    au.look(p, t < tGrasp || t > tDrinkEnd ? can : mouth + glm::vec3(0, 0, 1.0f));
    if (t > tMouth - 0.2f && t < tDrinkEnd + 0.2f) {
      const size_t h = static_cast<size_t>(au.s.joint(Role::Head));
      p.rotation[h] = glm::normalize(p.rotation[h] * glm::angleAxis(glm::radians(tilt.at(t)), glm::vec3(1, 0, 0)));
    }
    for (auto [tc, ev] : {std::pair{tGrasp, "grasp"}, std::pair{tMouth, "at_mouth"}, std::pair{tPut, "release"}})
      if (std::fabs(t - tc) < 0.5f / kAuthoredFps)
        m.sidecar["contacts"].push_back({{"effector", "left_hand"}, {"time", tc}, {"frame", f}, {"event", ev}, {"object", "can"},
                                         {"position", vec(au.palmOf(p, 0, palm))}, {"palm_offset", vec(palm)}});
    m.clip.addKey(t, std::move(p));
  }
  m.sidecar["objects"]["can"] = {{"radius", 0.033}, {"height", 0.12}, {"start", vec(can)}, {"end", vec(held)}, {"surface_height", can.y - 0.06f}};
  m.sidecar["mouth"] = vec(mouth);
  return m;
}

AuthoredMotion authorCatch() {
  Author au;
  const float duration = 2.4f, tLaunch = 0.4f, tCatch = 1.2f, tHeld = 1.6f;
  AuthoredMotion m{"catch", MotionClip(au.s), header("catch", frameCount(duration), au.hip)};
  const glm::vec3 ankle[2] = {{0.10f, 0.07f, -0.05f}, {-0.10f, 0.07f, 0.05f}};
  const float ballR = 0.12f;
  const glm::vec3 catchPos(0.0f, 1.27f, 0.45f), heldPos(0.0f, 1.22f, 0.32f);
  const glm::vec3 vCatch(0.0f, -3.924f, -6.0f);  // velocity at the catch (m/s): thrown from 4.8 m away
  const float g = -9.81f;
  auto ball = [&](float t) {
    if (t >= tCatch) return glm::vec3(0.0f);
    const float d = t - tCatch;
    return catchPos + vCatch * d + glm::vec3(0, 0.5f * g * d * d, 0);
  };
  const glm::vec3 palm[2] = {{-0.02f, -0.085f, 0.0f}, {0.02f, -0.085f, 0.0f}};
  Path<float> wgt{{{0.25f, 0.0f}, {0.95f, 1.0f}}};
  Path<glm::vec3> centre{{{0.25f, catchPos + glm::vec3(0, -0.1f, 0.05f)}, {1.0f, catchPos + glm::vec3(0, 0.0f, 0.05f)}, {tCatch, catchPos},
                          {tHeld, heldPos}}};
  Path<float> spread{{{0.25f, 0.25f}, {1.0f, ballR + 0.06f}, {tCatch, ballR + 0.012f}}};
  Path<float> crouch{{{0.2f, 0.0f}, {1.0f, 0.04f}, {tCatch + 0.15f, 0.07f}, {tHeld + 0.4f, 0.02f}}};
  Path<float> lean{{{0.2f, 0.0f}, {1.0f, 8.0f}, {tHeld, 2.0f}}};
  const int n = frameCount(duration);
  for (int f = 0; f < n; ++f) {
    const float t = static_cast<float>(f / kAuthoredFps);
    Pose p = au.body(glm::vec3(0, au.hip - 0.01f - crouch.at(t), 0), 0, lean.at(t), 0);
    if (!au.plant(p, ankle)) throw Error("authorCatch: a foot is out of reach");
    const glm::vec3 c = centre.at(t);
    for (int side = 0; side < 2; ++side) {
      Pose r = p;
      const float sx = side == 0 ? 1.0f : -1.0f;
      au.reach(r, side, c + glm::vec3(sx * spread.at(t), 0, 0), glm::vec3(sx * 0.35f, -0.3f, -0.1f), palm[side]);
      blendArm(au, p, r, side, wgt.at(t));
    }
    au.look(p, t < tLaunch ? catchPos + glm::vec3(0, 0, 4.8f) : (t < tCatch ? ball(t) : c));
    if (std::fabs(t - tCatch) < 0.5f / kAuthoredFps)
      for (int side = 0; side < 2; ++side)
        m.sidecar["contacts"].push_back({{"effector", side == 0 ? "left_hand" : "right_hand"}, {"time", tCatch}, {"frame", f}, {"event", "catch"},
                                         {"object", "ball"}, {"position", vec(au.palmOf(p, side, palm[side]))}, {"palm_offset", vec(palm[side])}});
    if (t >= tLaunch && t <= tCatch + 1e-4f) m.sidecar["objects"]["ball"]["trajectory"].push_back({{"time", t}, {"position", vec(ball(t) == glm::vec3(0.0f) ? catchPos : ball(t))}});
    m.clip.addKey(t, std::move(p));
  }
  m.sidecar["objects"]["ball"]["radius"] = ballR;
  m.sidecar["objects"]["ball"]["launch_time"] = tLaunch;
  m.sidecar["objects"]["ball"]["catch_time"] = tCatch;
  m.sidecar["objects"]["ball"]["catch_position"] = vec(catchPos);
  m.sidecar["objects"]["ball"]["velocity_at_catch"] = vec(vCatch);
  m.sidecar["objects"]["ball"]["held_position"] = vec(heldPos);
  return m;
}

AuthoredMotion authorPlace() {
  Author au;
  const float duration = 4.6f, tGrasp = 1.4f, tLift = 1.9f, tPlace = 3.2f, tBack = 4.1f;
  AuthoredMotion m{"place", MotionClip(au.s), header("place", frameCount(duration), au.hip)};
  const glm::vec3 ankle[2] = {{0.11f, 0.07f, 0.0f}, {-0.11f, 0.07f, 0.0f}};
  const glm::vec3 palm(0.02f, -0.085f, 0.0f);  // right palm centre (palm faces the body)
  const glm::vec3 table(-0.40f, 0.90f, 0.30f);  // object centre on a table at the right
  const glm::vec3 shelf(0.36f, 1.40f, 0.33f);   // object centre on a shelf at the left
  Path<float> wgt{{{0.4f, 0.0f}, {tGrasp, 1.0f}, {tPlace + 0.15f, 1.0f}, {tBack, 0.0f}}};
  Path<glm::vec3> grip{{{0.4f, table + glm::vec3(0.1f, 0.2f, -0.1f)}, {tGrasp, table}, {tGrasp + 0.1f, table}, {tLift, table + glm::vec3(0.05f, 0.15f, 0.0f)},
                        {tPlace, shelf}, {tPlace + 0.15f, shelf}, {tBack, shelf + glm::vec3(-0.1f, -0.1f, -0.15f)}}};
  Path<float> twist{{{0.4f, 0.0f}, {tGrasp, -35.0f}, {tLift, -25.0f}, {tPlace, 40.0f}, {tPlace + 0.15f, 40.0f}, {tBack + 0.3f, 0.0f}}};
  Path<float> lean{{{0.4f, 0.0f}, {tGrasp, 18.0f}, {tLift, 6.0f}, {tPlace, 0.0f}, {tBack, 0.0f}}};
  Path<float> crouch{{{0.4f, 0.0f}, {tGrasp, 0.05f}, {tLift, 0.01f}, {tBack, 0.01f}}};
  const int n = frameCount(duration);
  glm::vec3 held = table;
  for (int f = 0; f < n; ++f) {
    const float t = static_cast<float>(f / kAuthoredFps);
    Pose p = au.body(glm::vec3(0, au.hip - 0.01f - crouch.at(t), 0), 0, lean.at(t), twist.at(t));
    if (!au.plant(p, ankle)) throw Error("authorPlace: a foot is out of reach");
    Pose r = p;
    au.reach(r, 1, grip.at(t), glm::vec3(-0.3f, -0.35f, -0.1f), palm);
    blendArm(au, p, r, 1, wgt.at(t));
    if (t >= tGrasp - 1e-4f && t <= tPlace + 1e-4f) held = au.palmOf(p, 1, palm);
    au.look(p, t < tLift ? table : shelf);
    for (auto [tc, ev] : {std::pair{tGrasp, "grasp"}, std::pair{tPlace, "release"}})
      if (std::fabs(t - tc) < 0.5f / kAuthoredFps)
        m.sidecar["contacts"].push_back({{"effector", "right_hand"}, {"time", tc}, {"frame", f}, {"event", ev}, {"object", "box"},
                                         {"position", vec(au.palmOf(p, 1, palm))}, {"palm_offset", vec(palm)}});
    m.clip.addKey(t, std::move(p));
  }
  m.sidecar["objects"]["box"] = {{"size", 0.10}, {"start", vec(table)}, {"end", vec(held)}};
  m.sidecar["objects"]["table"] = {{"top_height", table.y - 0.05f}, {"side", "right"}};
  m.sidecar["objects"]["shelf"] = {{"top_height", shelf.y - 0.05f}, {"side", "left"}};
  return m;
}

std::vector<AuthoredMotion> authorAllMotions() { return {authorWalk(), authorDrink(), authorCatch(), authorPlace()}; }

std::vector<std::string> writeAuthoredMotions(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the folder (" + ec.message() + ")");
  std::vector<std::string> out;
  for (const auto& m : authorAllMotions()) {
    const std::string bvh = dir + "/" + m.name + ".bvh", js = dir + "/" + m.name + ".json";
    BvhWriteOptions o;
    o.rootOffset = glm::vec3(0, mannequinHipHeight(m.clip.skeleton()), 0);
    saveBvh(bvh, m.clip, kAuthoredFps, o);
    std::ofstream f(js);
    if (!f) throw Error(js + ": cannot open for writing");
    f << m.sidecar.dump(2) << "\n";
    out.push_back(bvh);
    out.push_back(js);
  }
  return out;
}

}  // namespace gp
