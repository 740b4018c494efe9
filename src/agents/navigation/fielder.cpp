#include "agents/navigation/fielder.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp {

namespace {
glm::vec3 eyeOf(const Skeleton& s, const WalkFrame& f) {
  const auto p = jointPositions(s, f.pose, f.root);
  const int l = s.joint(Role::LeftEye), r = s.joint(Role::RightEye);
  if (l >= 0 && r >= 0) return 0.5f * (p[static_cast<size_t>(l)] + p[static_cast<size_t>(r)]);
  const int h = s.joint(Role::Head);
  return h >= 0 ? p[static_cast<size_t>(h)] : f.root.translation;
}
}  // namespace

MannequinFielder::MannequinFielder(std::shared_ptr<const WalkCycle> cycle, const PlanarFrame& start, FielderParams p)
    : gen_(cycle ? cycle : throw Error("fielder: no walk cycle")), p_(p) {
  p_.standSpeed = std::isfinite(p_.standSpeed) ? std::clamp(p_.standSpeed, 0.0f, 1.0f) : 0.15f;
  p_.destinationAhead = std::isfinite(p_.destinationAhead) ? std::clamp(p_.destinationAhead, 2.0f, 10.0f) : 3.0f;
  if (!std::isfinite(p_.maxSpeed) || p_.maxSpeed < 0) p_.maxSpeed = 0.0f;
  gen_.start(start);
  WalkFrame f;
  gen_.frame(f);
  eye_ = eyeOf(gen_.cycle().skeleton(), f);
  eyeHeight_ = eye_.y;  // standing, on the floor at y = 0
  lot_ = vision::LotFielder(eyeHeight_, p_.lot);
  lastPos_ = gen_.body().p;
}

float fielderSpeedLimit(const WalkCycle& c, const FielderParams& p) {
  const float walkMax = 3.0f * 2.0f * c.speed();
  return p.maxSpeed > 0 ? std::min(p.maxSpeed, walkMax) : walkMax;
}

float MannequinFielder::speedLimit() const { return fielderSpeedLimit(gen_.cycle(), p_); }

float fielderEyeHeight(const std::shared_ptr<const WalkCycle>& c) {
  WalkGenerator g(c ? c : throw Error("fielder: no walk cycle"));
  g.start({{0, 0}, 0});
  WalkFrame f;
  g.frame(f);
  return eyeOf(g.cycle().skeleton(), f).y;
}

float steerFielder(WalkGenerator& g, glm::vec2 v, float lim, const FielderParams& p) {
  float speed = glm::length(v);
  if (speed > lim) {
    v *= lim / speed;
    speed = lim;
  }
  if (speed < p.standSpeed) {
    while (!g.destinations().empty()) g.removeDestination(0);
    return speed;
  }
  // Quicker and longer steps together: the walk's speed is clip speed x modifier x extent.
  const float ratio = speed / std::max(0.05f, g.cycle().speed());
  WalkTransforms t;
  t.extentLength = std::clamp(std::sqrt(ratio), 0.5f, 2.0f);
  t.speedModifier = std::clamp(ratio / t.extentLength, 0.1f, 3.0f);
  g.setTransforms(t);
  const glm::vec2 here = g.body().p;
  const float ahead = std::max(speed * p.lot.lookahead, p.destinationAhead * g.cycle().stepLength() * t.extentLength);
  const glm::vec2 dest = here + v / speed * ahead;
  if (g.destinations().size() == 1)
    g.moveDestination(0, dest);
  else {
    while (!g.destinations().empty()) g.removeDestination(0);
    g.addDestination(dest);
  }
  return speed;
}

void MannequinFielder::steer(const glm::vec3& v3) { requested_ = steerFielder(gen_, glm::vec2(v3.x, v3.z), speedLimit(), p_); }

void MannequinFielder::advance(const vision::BallObservation& ball, float dt, WalkFrame& out) {
  if (!std::isfinite(dt) || dt < 0) dt = 0.0f;
  const glm::vec2 here = gen_.body().p;
  const glm::vec3 pos(here.x, 0.0f, here.y), vel(vel_.x, 0.0f, vel_.y);
  const bool wasEngaged = lot_.engaged();
  const glm::vec3 want = lot_.desiredVelocity(ball, pos, vel);
  // One footstep at a time: the path is re-aimed when a step starts (and when the strategy starts),
  // so each footfall is planned towards where the strategy wants the fielder.
  if (lot_.engaged() && (!wasEngaged || first_ || !gen_.walking() || lastLanded_ >= 0)) steer(want);
  first_ = false;
  gen_.advance(dt, out);
  lastLanded_ = out.landed;
  eye_ = eyeOf(gen_.cycle().skeleton(), out);
  const glm::vec2 now = gen_.body().p;
  if (dt > 0) vel_ = (now - lastPos_) / dt;
  lastPos_ = now;
}

MannequinCatchResult simulateMannequinCatch(std::shared_ptr<const WalkCycle> cycle, const vision::Launch& launch,
                                            const PlanarFrame& start, const FielderParams& p, float catchRadius, float dt,
                                            float maxTime) {
  vision::validate(launch);
  if (!(std::isfinite(dt) && dt > 0 && dt <= 0.1f)) throw Error("fielder: dt must be in (0, 0.1] s");
  if (!(std::isfinite(catchRadius) && catchRadius > 0)) throw Error("fielder: catch radius must be > 0 m");
  if (!(std::isfinite(maxTime) && maxTime > 0 && maxTime <= 600)) throw Error("fielder: max time must be in (0, 600] s");
  MannequinFielder f(std::move(cycle), start, p);
  MannequinCatchResult r;
  vision::BallState ball{launch.from, vision::launchVelocity(launch)};
  const glm::vec2 s0 = start.p;
  bool engaged = false;
  glm::vec2 prev = s0;
  const int steps = static_cast<int>(std::ceil(maxTime / dt));
  for (int i = 0; i < steps; ++i) {
    const vision::BallObservation obs{ball.position, ball.velocity,
                                      vision::projectileAcceleration(ball.velocity, launch.drag, launch.gravity)};
    const glm::vec3 eyeBefore = f.eye();
    WalkFrame fr;
    f.advance(obs, dt, fr);
    engaged = engaged || f.engaged();
    const glm::vec2 now = f.generator().body().p;
    r.peakSpeed = std::max(r.peakSpeed, glm::length(now - prev) / dt);
    prev = now;
    const vision::BallState nb = vision::stepProjectile(ball, dt, launch.drag, launch.gravity);
    ++r.frames;
    const glm::vec3 eye = f.eye();
    if (engaged && ball.position.y >= eyeBefore.y && nb.position.y < eye.y) {
      // Interpolate the moment the ball passes the eye's height within the frame.
      const float a0 = ball.position.y - eyeBefore.y, a1 = nb.position.y - eye.y;
      const float a = a0 / std::max(1e-9f, a0 - a1);
      const glm::vec3 b = ball.position + a * (nb.position - ball.position), e = eyeBefore + a * (eye - eyeBefore);
      r.crossingTime = (static_cast<float>(i) + a) * dt;
      r.closestApproach = glm::length(b - e);
      r.requiredSpeed = glm::length(glm::vec2(b.x, b.z) - s0) / std::max(1e-3f, r.crossingTime);
      r.outcome = r.closestApproach <= catchRadius ? vision::CatchOutcome::Caught : vision::CatchOutcome::Missed;
      return r;
    }
    ball = nb;
    if (!engaged && ball.position.y < 0.0f && ball.velocity.y < 0.0f) {
      r.outcome = vision::CatchOutcome::NeverAboveEye;
      return r;
    }
  }
  r.outcome = engaged ? vision::CatchOutcome::Missed : vision::CatchOutcome::NeverAboveEye;
  return r;
}

}  // namespace gp
