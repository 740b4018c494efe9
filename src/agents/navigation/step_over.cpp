#include "agents/navigation/step_over.h"

#include <algorithm>
#include <cmath>

#include "mannequin/ik.h"
#include "world/physical_object.h"

namespace gp {

namespace {
float fin(float v, float def, float lo, float hi) { return std::isfinite(v) ? std::clamp(v, lo, hi) : def; }
float smooth(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}
// The mannequin's shoe (body_mesh.cpp) at leg length 0.86 m: the heel 0.07 m behind and below the
// ankle, the ball (toe joint) 0.14 m ahead of it, the tip 0.075 m beyond the ball.
constexpr float kHeelBack = 0.07f, kAnkleToBall = 0.14f, kTip = 0.075f, kAnkleSole = 0.07f, kBallSole = 0.02f;
float legScale(const Skeleton& s) { return (s.legLength() > 0 ? s.legLength() : 0.86f) / 0.86f; }
// Along the foot, from the ball: the centre (heel-tip midpoint) and half the sole's length.
float ballToCentre(float k) { return 0.5f * (kTip - (kAnkleToBall + kHeelBack)) * k; }
float halfFoot(float k) { return 0.5f * (kTip + kAnkleToBall + kHeelBack) * k; }
}  // namespace

StepOverParams StepOverParams::clamped() const {
  StepOverParams d, r;
  r.maxStepHeight = fin(maxStepHeight, d.maxStepHeight, 0.2f, 0.5f);
  r.maxStepWidth = fin(maxStepWidth, d.maxStepWidth, 0.0f, 2.0f);
  r.tendency = fin(tendency, d.tendency, 0.0f, 1.0f);
  r.leadClearance = fin(leadClearance, d.leadClearance, 0.0f, 1.0f);
  r.trailClearance = fin(trailClearance, d.trailClearance, 0.0f, 1.0f);
  r.leadCross = fin(leadCross, d.leadCross, 0.05f, 0.95f);
  r.trailCross = fin(trailCross, d.trailCross, 0.05f, 0.95f);
  r.landingGap = fin(landingGap, d.landingGap, 0.0f, 0.5f);
  r.overhang = fin(overhang, d.overhang, 0.0f, 0.2f);
  r.maxStrideSteps = fin(maxStrideSteps, d.maxStrideSteps, 2.0f, 3.5f);
  return r;
}

StepObstacle StepObstacle::fromObject(const PhysicalObject& o) {
  StepObstacle s;
  const glm::vec3 c = o.centre(), h = o.halfExtents();
  const glm::quat q = *o.orientation.ptr();
  const glm::vec3 ax = q * glm::vec3(1, 0, 0);
  s.centre = {c.x, c.z};
  s.halfSize = {std::max(h.x, 1e-4f), std::max(h.z, 1e-4f)};
  s.yaw = std::atan2(-ax.z, ax.x);
  s.height = std::max(1e-4f, c.y + h.y);
  const auto f = o.feature("step_over");
  s.stepOverFeature = f ? static_cast<float>(*f) : 0.0f;
  return s;
}

void StepObstacle::span(glm::vec2 origin, glm::vec2 dir, float& nearX, float& farX) const {
  const float l = glm::length(dir);
  const glm::vec2 u = l > 1e-9f ? dir / l : glm::vec2(0, 1);
  const glm::vec2 ax{std::cos(yaw), -std::sin(yaw)}, az{std::sin(yaw), std::cos(yaw)};
  const float c = glm::dot(centre - origin, u);
  const float r = halfSize.x * std::abs(glm::dot(ax, u)) + halfSize.y * std::abs(glm::dot(az, u));
  nearX = c - r;
  farX = c + r;
}

StepOverDecision decideStepOver(const StepObstacle& o, glm::vec2 dir, float legLength, const StepOverParams& params,
                                double draw) {
  const StepOverParams p = params.clamped();
  StepOverDecision d;
  const float leg = std::isfinite(legLength) && legLength > 0 ? legLength : 0.86f;
  float n, f;
  o.span({0, 0}, dir, n, f);
  d.heightRatio = std::max(0.0f, o.height) / leg;
  d.widthRatio = (f - n) / leg;
  d.probability = p.tendency * std::clamp(std::isfinite(o.stepOverFeature) ? o.stepOverFeature : 0.0f, 0.0f, 1.0f);
  if (!(d.heightRatio < p.maxStepHeight)) {
    d.reason = "too high";
  } else if (!(d.widthRatio < p.maxStepWidth)) {
    d.reason = "too wide";
  } else {
    d.affords = true;
    d.stepOver = std::isfinite(draw) && draw < d.probability;
    d.reason = d.stepOver ? "step over" : "declined";
  }
  return d;
}

void footSolePoints(const Skeleton& s, const std::vector<RigidTransform>& world, int foot, glm::vec3 out[5]) {
  const float k = legScale(s);
  const RigidTransform& a = world[static_cast<size_t>(s.joint(foot == 0 ? Role::LeftFoot : Role::RightFoot))];
  const RigidTransform& t = world[static_cast<size_t>(s.joint(foot == 0 ? Role::LeftToe : Role::RightToe))];
  out[0] = a.apply(glm::vec3(0, -kAnkleSole, -kHeelBack) * k);
  out[1] = a.apply(glm::vec3(0, -kAnkleSole, 0.5f * (kAnkleToBall - kHeelBack)) * k);
  out[2] = t.apply(glm::vec3(0, -kBallSole, 0) * k);
  out[3] = t.apply(glm::vec3(0, -kBallSole, 0.5f * kTip) * k);
  out[4] = t.apply(glm::vec3(0, -kBallSole, kTip) * k);
}

const char* phaseName(StepOverPhase p) {
  switch (p) {
    case StepOverPhase::Idle: return "idle";
    case StepOverPhase::Approaching: return "approaching";
    case StepOverPhase::Planned: return "planned";
    case StepOverPhase::Crossing: return "crossing";
    case StepOverPhase::Done: return "done";
    case StepOverPhase::Aborted: return "aborted";
  }
  return "?";
}

const char* eventName(StepOverEvent::Kind k) {
  switch (k) {
    case StepOverEvent::Planned: return "step_over_planned";
    case StepOverEvent::LeadCrossing: return "step_over_lead";
    case StepOverEvent::TrailCrossing: return "step_over_trail";
    case StepOverEvent::Done: return "step_over_done";
    case StepOverEvent::Aborted: return "step_over_aborted";
  }
  return "?";
}

StepOverPlanner::StepOverPlanner(StepOverParams p) : p_(p.clamped()) {}

void StepOverPlanner::cancel() {
  if (active()) pendingRestore_ = true;
  phase_ = StepOverPhase::Idle;
  stage_ = 0;
  crossingFoot_ = -1;
}

void StepOverPlanner::begin(const StepObstacle& o, const WalkGenerator& g) {
  obstacle_ = o;
  const PlanarFrame b = g.body();
  origin_ = b.p;
  dir_ = rotateYaw({0, 1}, b.yaw);
  o.span(origin_, dir_, near_, far_);
  top_ = std::max(0.0f, o.height);
  phase_ = StepOverPhase::Approaching;
  stage_ = 0;
  lead_ = crossingFoot_ = -1;
  extent_ = -1.0f;
  height_ = 1.0f;
  peak_ = -1.0f;
  pendingRestore_ = false;
  begun_ = true;
}

StepOverPlanner::Plan StepOverPlanner::ideal(float sn, float k) const {
  Plan pl;
  const float xc = 0.5f * (near_ + far_), hd = 0.5f * (far_ - near_);
  const float need = hd + halfFoot(k) + p_.landingGap;  // (1 - f) S >= need: the lead heel lands clear
  pl.stride = std::min(std::max(2.0f * sn, need / (1.0f - p_.leadCross)), p_.maxStrideSteps * sn);
  pl.leadFrac = std::min(p_.leadCross, 1.0f - need / pl.stride);
  const float bc = ballToCentre(k);
  pl.leadOff = xc - pl.leadFrac * pl.stride - bc;
  pl.trailOff = xc - p_.trailCross * pl.stride - bc;
  pl.leadLand = pl.leadOff + pl.stride;
  pl.trailLand = pl.trailOff + pl.stride;
  return pl;
}

bool StepOverPlanner::fromTakeOff(float lb, float sn, float k, Plan& pl, std::string& why) const {
  // The thesis's placement: the lead rests at lb; the difference d to the obstacle fixes its stride.
  const float xc = 0.5f * (near_ + far_), hd = 0.5f * (far_ - near_);
  const float bc = ballToCentre(k), hf = halfFoot(k);
  const float d = xc - (lb + bc);
  const float need = hd + hf + p_.landingGap;
  pl.stride = std::max(d / p_.leadCross, d + need);
  pl.leadFrac = d / pl.stride;
  pl.leadOff = lb;
  pl.leadLand = lb + pl.stride;
  pl.trailOff = xc - p_.trailCross * pl.stride - bc;
  pl.trailLand = pl.trailOff + pl.stride;
  if (pl.stride > p_.maxStrideSteps * sn * 1.15f) {
    why = "obstacle too far from the lead foot's take-off for one stride";
    return false;
  }
  if (pl.leadFrac < 0.55f || pl.trailOff - lb < 0.3f * sn || pl.trailOff + bc + hf > near_ - 0.02f) {
    why = "obstacle too close to place the trail foot before it";
    return false;
  }
  return true;
}

float StepOverPlanner::peakFraction(const WalkCycle& c, int foot, float spatial) const {
  const float s0 = c.swingStart(foot), dur = c.swingDuration(foot);
  const float total = c.toePath(foot, s0, s0 + dur);
  if (!(total > 1e-6f)) return std::clamp(spatial, 0.05f, 0.95f);
  float lo = 0.0f, hi = 1.0f;
  for (int i = 0; i < 24; ++i) {
    const float m = 0.5f * (lo + hi);
    (c.toePath(foot, s0, s0 + m * dur) / total < spatial ? lo : hi) = m;
  }
  return std::clamp(0.5f * (lo + hi), 0.05f, 0.95f);
}

void StepOverPlanner::startCrossing(const WalkGenerator& g, int foot, float from, float to, float clearance, float dt) {
  const WalkCycle& c = g.cycle();
  const float k = legScale(c.skeleton());
  crossingFoot_ = foot;
  clearance_ = clearance;
  swingFrom_ = from + ballToCentre(k);
  swingTo_ = to + ballToCentre(k);
  const float xc = 0.5f * (near_ + far_);
  const float spatial = std::clamp((xc - swingFrom_) / std::max(1e-3f, swingTo_ - swingFrom_), 0.0f, 1.0f);
  peak_ = peakFraction(c, foot, spatial);
  const float tip0 = swingFrom_ + halfFoot(k);
  const float band = (near_ - p_.overhang - tip0) / std::max(1e-3f, swingTo_ - swingFrom_);
  uBand_ = std::max(0.05f, peakFraction(c, foot, std::clamp(band, 0.0f, 1.0f)));
  // Better: play the step on a copy of the generator (the lift changes no horizontal motion) and
  // read when the foot reaches the obstacle and when its centre passes the middle.
  if (std::isfinite(dt) && dt > 0) {
    WalkGenerator sim = g;
    const float per = std::max(1e-3f, c.stepPeriod(foot));
    const float du = dt * g.transforms().speedModifier / per;
    bool reached = false, centred = false;
    for (int i = 1; i <= 600; ++i) {
      WalkFrame f;
      sim.advance(dt, f);
      if (f.landed >= 0 || !f.walking) break;
      const auto world = forwardKinematics(c.skeleton(), f.pose, f.root);
      glm::vec3 q[5];
      footSolePoints(c.skeleton(), world, foot, q);
      float xmax = -1e9f;
      for (const auto& v : q) xmax = std::max(xmax, x({v.x, v.z}));
      const float centre = 0.5f * (x({q[0].x, q[0].z}) + x({q[4].x, q[4].z}));
      if (!reached && xmax >= near_ - p_.overhang) {
        reached = true;
        uBand_ = std::max(0.05f, static_cast<float>(i) * du);
      }
      if (!centred && centre >= xc) {
        centred = true;
        peak_ = std::clamp(static_cast<float>(i) * du, 0.05f, 0.95f);
      }
      if (reached && centred) break;
    }
  }
  float natural = 0.0f;
  const float s0 = c.swingStart(foot), dur = c.swingDuration(foot);
  for (int i = 0; i <= 20; ++i) natural = std::max(natural, c.foot(foot, s0 + dur * static_cast<float>(i) / 20.0f).sole - c.floorY());
  height_ = natural > 1e-3f ? std::clamp((top_ + clearance) / natural, 1.0f, 3.0f) : 1.0f;
  uExit_ = -1.0f;
  swingTime_ = 0.0f;
}

void StepOverPlanner::stepStart(const WalkGenerator& g, StepOverUpdate& u, float dt) {
  const WalkCycle& c = g.cycle();
  const float sn = std::max(0.05f, c.stepLength());
  const float k = legScale(c.skeleton());
  const float P = x(g.plannedFootfall().p);  // ball of the foot now swinging, where it will rest
  const int swing = 1 - g.planted();
  auto abort = [&](const std::string& why) {
    phase_ = StepOverPhase::Aborted;
    pendingRestore_ = true;
    crossingFoot_ = -1;
    u.events.push_back({StepOverEvent::Aborted, -1, 0.0f, why});
  };
  switch (stage_) {
    case 0: {
      if (!g.walking()) return;
      const Plan pl = ideal(sn, k);
      const float R = pl.leadOff - P;
      if (R > 0.5f * sn) {
        // Approach: within three steps, regulate the next step so that a later footfall meets the
        // lead's take-off; farther away, walk normally.
        const float m = std::max(1.0f, std::round(R / sn));
        extent_ = m > 3.0f ? -1.0f : std::clamp((R - (m - 1.0f) * sn) / sn, 0.7f, 1.3f);
        return;
      }
      std::string why;
      Plan fp;
      if (std::abs(R) <= 0.05f * sn) {
        fp = pl;
        fp.leadOff = P;
      } else if (!fromTakeOff(P, sn, k, fp, why)) {
        abort(why);
        return;
      }
      plan_ = fp;
      lead_ = swing;
      leadAt_ = P;
      stage_ = 1;
      phase_ = StepOverPhase::Planned;
      extent_ = std::clamp((plan_.trailOff - P) / sn, 0.2f, 2.0f);  // the placement step
      // The thesis's measure: TTC of the obstacle (its near face) minus TTC of where the lead foot
      // comes to rest (its ball), over the normal step time; at a constant speed, distances in steps.
      u.events.push_back({StepOverEvent::Planned, lead_, (near_ - P) / sn, {}});
      return;
    }
    case 1:  // the trail foot is stepping to its take-off; the next step is the lead's crossing
      trailAt_ = P;
      extent_ = std::clamp((plan_.leadLand - P) / sn, 0.2f, 2.0f);
      stage_ = 2;
      return;
    case 2:  // the lead foot crosses now
      leadLandAt_ = P;
      extent_ = std::clamp((plan_.trailLand - P) / sn, 0.2f, 2.0f);
      startCrossing(g, swing, leadAt_, P, p_.leadClearance, dt);
      phase_ = StepOverPhase::Crossing;
      stage_ = 3;
      u.events.push_back({StepOverEvent::LeadCrossing, swing, 0.0f, {}});
      return;
    case 3:  // the trail foot crosses now
      extent_ = -1.0f;
      startCrossing(g, swing, trailAt_, P, p_.trailClearance, dt);
      stage_ = 4;
      u.events.push_back({StepOverEvent::TrailCrossing, swing, 0.0f, {}});
      return;
    default:  // the trail foot has landed beyond the obstacle
      phase_ = StepOverPhase::Done;
      pendingRestore_ = true;
      crossingFoot_ = -1;
      u.events.push_back({StepOverEvent::Done, -1, 0.0f, {}});
      return;
  }
}

void StepOverPlanner::applyLift(const WalkGenerator& g, WalkFrame& f, StepOverUpdate& u) {
  if (crossingFoot_ < 0 || !f.walking || 1 - f.planted != crossingFoot_) return;
  const Skeleton& s = g.cycle().skeleton();
  const float k = legScale(s);
  const auto world = forwardKinematics(s, f.pose, f.root);
  glm::vec3 pts[5];
  footSolePoints(s, world, crossingFoot_, pts);
  float xmin = 1e9f, xmax = -1e9f, ymin = 1e9f;
  for (const auto& q : pts) {
    const float px = x({q.x, q.z});
    xmin = std::min(xmin, px);
    xmax = std::max(xmax, px);
    ymin = std::min(ymin, q.y);
  }
  const float lo = near_ - p_.overhang, hi = far_ + p_.overhang, H = top_ + clearance_;
  const float hf = halfFoot(k);
  const float uNow = std::clamp(swingTime_ / std::max(1e-3f, g.cycle().stepPeriod(crossingFoot_)), 0.0f, 1.0f);
  float req;
  if (xmax >= lo && xmin <= hi) {
    req = H;
  } else if (xmax < lo) {
    const float x0 = swingFrom_ + hf;  // the tip at lift-off
    req = H * std::max(smooth((xmax - x0) / std::max(1e-3f, lo - x0)), smooth(uNow / uBand_));
  } else {
    // Past the far side: nothing is under the foot, so it comes down over the time left.
    if (uExit_ < 0) uExit_ = uNow;
    req = H * (1.0f - smooth((uNow - uExit_) / std::max(0.02f, 1.0f - uExit_)));
  }
  const float dy = req - ymin;
  if (!(dy > 1e-4f)) return;
  const int ankle = s.joint(crossingFoot_ == 0 ? Role::LeftFoot : Role::RightFoot);
  const auto local = forwardKinematics(s, f.pose);
  const RigidTransform& a = local[static_cast<size_t>(ankle)];
  solveLimb(s, f.pose, crossingFoot_ == 0 ? Limb::LeftLeg : Limb::RightLeg, a.translation + glm::vec3(0, dy, 0),
            std::nullopt, a.rotation);
  u.lifted = true;
}

StepOverUpdate StepOverPlanner::update(WalkGenerator& g, WalkFrame& f, float dt, const WalkTransforms& base) {
  StepOverUpdate u;
  u.transforms = base.clamped();
  if (!active()) {
    if (pendingRestore_) {
      pendingRestore_ = false;
      g.setTransforms(u.transforms);
      g.frame(f);
    }
    u.phase = phase_;
    return u;
  }
  const bool start = begun_ || f.landed >= 0;
  begun_ = false;
  // Cycle time into the current step (the generator plays dt x speed modifier of its cycle).
  if (std::isfinite(dt) && dt > 0) swingTime_ += dt * g.transforms().speedModifier;
  if (start) stepStart(g, u, dt);
  if (!active()) {  // done or aborted in this call
    pendingRestore_ = false;
    g.setTransforms(u.transforms);
    g.frame(f);
    u.phase = phase_;
    return u;
  }
  WalkTransforms t = u.transforms;
  if (extent_ > 0) t.extentLength = extent_;
  if (crossingFoot_ >= 0) {
    t.extentHeight = height_;
    t.peak = peak_;
  }
  t = t.clamped();
  const bool changed = t.extentHeight != g.transforms().extentHeight || t.peak != g.transforms().peak;
  g.setTransforms(t);
  if (changed) g.frame(f);
  applyLift(g, f, u);
  u.transforms = t;
  u.phase = phase_;
  return u;
}

}  // namespace gp
