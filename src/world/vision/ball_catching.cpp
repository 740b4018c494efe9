#include "world/vision/ball_catching.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "comms/error.h"
#include "world/floor_plane.h"
#include "world/vision/oriented_box.h"

namespace gp::vision {

namespace {

// Horizontal distances below this (m) are treated as this, so angles' tangents and rates stay finite.
constexpr float kMinHorizontal = 1e-3f;
// The LOT fielder's desired position is reached in no less than this (s).
constexpr float kMinReachTime = 0.02f;

glm::vec2 unitOr(glm::vec2 v, glm::vec2 fallback) {
  const float l = glm::length(v);
  return l > 1e-6f ? v / l : fallback;
}

// Signed floor on |v|: keeps the sign, never lets it reach zero.
float awayFromZero(float v, float floor) { return v >= 0.0f ? std::max(v, floor) : std::min(v, -floor); }

// Smallest tau > 0 at which y + vy tau + ay tau^2 / 2 equals `level`; empty if none.
std::optional<float> timeToLevel(float y, float vy, float ay, float level) {
  const float c = y - level;
  if (std::abs(ay) < 1e-9f) {
    if (std::abs(vy) < 1e-9f) return std::nullopt;
    const float t = -c / vy;
    return t > 0.0f ? std::optional<float>(t) : std::nullopt;
  }
  const float disc = vy * vy - 2.0f * ay * c;
  if (disc < 0.0f) return std::nullopt;
  const float s = std::sqrt(disc);
  const float t1 = (-vy - s) / ay, t2 = (-vy + s) / ay;
  const float lo = std::min(t1, t2), hi = std::max(t1, t2);
  if (lo > 0.0f) return lo;
  if (hi > 0.0f) return hi;
  return std::nullopt;
}

void validate(const BallObservation& b) {
  requireFinite(b.position, "ball catching: ball position");
  requireFinite(b.velocity, "ball catching: ball velocity");
  requireFinite(b.acceleration, "ball catching: ball acceleration");
}

}  // namespace

OpticalState opticalState(const BallObservation& ball, glm::vec3 eye, glm::vec3 eyeVelocity) {
  const glm::vec3 r = ball.position - eye;
  const glm::vec3 u = ball.velocity - eyeVelocity;
  OpticalState o;
  o.horizontalDistance = glm::length(xz(r));
  const float rho = std::max(o.horizontalDistance, kMinHorizontal);
  const float rhoDot = (r.x * u.x + r.z * u.z) / rho;
  o.tanPsi = r.y / rho;
  o.dTanPsi = (u.y * rho - r.y * rhoDot) / (rho * rho);
  o.alphaDeg = glm::degrees(std::atan2(r.z, r.x));
  o.dAlphaDeg = glm::degrees((r.x * u.z - r.z * u.x) / (rho * rho));
  return o;
}

// ---- LOT ----

LotFielder::LotFielder(float eyeHeight, LotParams params) : h_(eyeHeight), p_(params) {
  requireFinite(eyeHeight, "LOT fielder: eye height");
  requireFinite(params.lookahead, "LOT fielder: lookahead");
  if (!(eyeHeight > 0.0f && eyeHeight <= 3.0f)) throw Error("LOT fielder: eye height must be in (0, 3] m");
  if (params.lookahead < 0.05f || params.lookahead > 5.0f) throw Error("LOT fielder: lookahead must be in [0.05, 5] s");
}

glm::vec3 LotFielder::desiredVelocity(const BallObservation& ball, glm::vec3 fielder, glm::vec3 fielderVel) {
  validate(ball);
  requireFinite(fielder, "LOT fielder: position");
  requireFinite(fielderVel, "LOT fielder: velocity");
  const glm::vec3 eye = fielder + glm::vec3(0.0f, h_, 0.0f);
  const glm::vec2 d = xz(ball.position) - xz(eye);
  const glm::vec2 u = xz(ball.velocity) - xz(fielderVel);
  if (!engaged_) {
    if (ball.position.y <= eye.y) return glm::vec3(0.0f);
    engaged_ = true;
    ref_ = unitOr(d, unitOr(xz(ball.velocity), glm::vec2(0.0f, 1.0f)));
    side_ = glm::vec2(ref_.y, -ref_.x);
    vPsi_ = opticalState(ball, eye, fielderVel).dTanPsi;
    const float dx = glm::dot(d, side_), dz = awayFromZero(glm::dot(d, ref_), kMinHorizontal);
    vAlpha_ = (glm::dot(u, side_) * dz - dx * glm::dot(u, ref_)) / (dz * dz);
  }
  // Look ahead t, or less if the ball would be below eye height by then.
  float t = p_.lookahead;
  if (predictPosition({ball.position, ball.velocity}, ball.acceleration, t).y < eye.y) {
    const auto tau = timeToLevel(ball.position.y, ball.velocity.y, ball.acceleration.y, eye.y);
    if (!tau) return glm::vec3(d.x, 0.0f, d.y) / p_.lookahead;  // already below: close on it
    t = std::clamp(*tau, 0.0f, p_.lookahead);
  }
  const glm::vec3 pb = predictPosition({ball.position, ball.velocity}, ball.acceleration, t);
  const OpticalState now = opticalState(ball, eye, fielderVel);
  const float dz = awayFromZero(glm::dot(d, ref_), kMinHorizontal);
  const float tanAlpha = glm::dot(d, side_) / dz;
  const float tanPsiD = std::max(now.tanPsi + vPsi_ * t, 1e-3f);
  const float tanAlphaD = tanAlpha + vAlpha_ * t;
  // The predicted ball in the reference frame centred on the fielder's eye.
  const glm::vec2 b = xz(pb) - xz(eye);
  const float xb = glm::dot(b, side_), zb = glm::dot(b, ref_);
  const float height = std::max(pb.y - eye.y, 0.0f);
  const float zfd = zb - height / (tanPsiD * std::sqrt(tanAlphaD * tanAlphaD + 1.0f));
  const float xfd = xb - tanAlphaD * (zb - zfd);
  // Reach it in t, but never divide a last millimetre by a vanishing t (a velocity spike).
  const glm::vec2 v = (xfd * side_ + zfd * ref_) / std::max(t, kMinReachTime);
  return glm::vec3(v.x, 0.0f, v.y);
}

// ---- Chapman / Tresilian ----

ChapmanFielder::ChapmanFielder(float eyeHeight, ChapmanParams params) : h_(eyeHeight), p_(params) {
  requireFinite(eyeHeight, "Chapman fielder: eye height");
  requireFinite(params.psiGain, "Chapman fielder: psi gain");
  requireFinite(params.c, "Chapman fielder: c");
  if (!(eyeHeight > 0.0f && eyeHeight <= 3.0f)) throw Error("Chapman fielder: eye height must be in (0, 3] m");
  if (params.psiGain < 0.0f || params.psiGain > 1000.0f) throw Error("Chapman fielder: psi gain must be in [0, 1000] m/s");
  if (params.c < 1.0f || params.c > 10000.0f) throw Error("Chapman fielder: c must be in [1, 10000]");
}

glm::vec3 ChapmanFielder::acceleration(const BallObservation& ball, glm::vec3 fielder, glm::vec3 fielderVel) {
  validate(ball);
  requireFinite(fielder, "Chapman fielder: position");
  requireFinite(fielderVel, "Chapman fielder: velocity");
  const glm::vec3 eye = fielder + glm::vec3(0.0f, h_, 0.0f);
  const OpticalState o = opticalState(ball, eye, fielderVel);
  if (!engaged_) {
    if (ball.position.y <= eye.y) return glm::vec3(0.0f);
    engaged_ = true;
    vPsi0_ = o.dTanPsi;
  }
  const glm::vec2 toBall = unitOr(xz(ball.position) - xz(eye), glm::vec2(0.0f));
  const glm::vec2 across(-toBall.y, toBall.x);  // the direction in which alpha grows
  const float a1 = -p_.psiGain * (o.dTanPsi - vPsi0_);
  const float a2 = o.dAlphaDeg / p_.c;
  const glm::vec2 a = a1 * toBall + a2 * across;
  return glm::vec3(a.x, 0.0f, a.y);
}

// ---- Simulation ----

const char* toString(CatchStrategy s) { return s == CatchStrategy::ChapmanTresilian ? "chapman" : "lot"; }

const char* toString(CatchOutcome o) {
  switch (o) {
    case CatchOutcome::Caught: return "caught";
    case CatchOutcome::Missed: return "missed";
    case CatchOutcome::NeverAboveEye: return "never_above_eye";
  }
  return "missed";
}

std::string CatchResult::summary() const {
  char buf[400];
  if (outcome == CatchOutcome::NeverAboveEye) {
    std::snprintf(buf, sizeof buf, "never_above_eye: the ball never rose above eye height; closest %.2f m", minDistance);
    return buf;
  }
  int n = std::snprintf(buf, sizeof buf,
                        "%s: eye %.2f m from the ball as it fell through eye height at t = %.2f s; ran %.1f m, peak %.1f m/s "
                        "(a straight run needed %.1f m/s)",
                        toString(outcome), closestApproach, crossingTime, pathLength, peakSpeed, requiredSpeed);
  if (speedLimited() && n > 0 && n < static_cast<int>(sizeof buf))
    std::snprintf(buf + n, sizeof buf - n, "; held to the speed limit for %.2f s", timeAtSpeedLimit);
  return buf;
}

float turnBackDistance(const std::vector<CatchSample>& path, glm::vec3 towards) {
  if (path.size() < 3) return 0.0f;
  const glm::vec2 start = xz(path.front().fielder);
  const glm::vec2 dir = unitOr(xz(towards) - start, glm::vec2(0.0f, 1.0f));
  const size_t n = path.size();
  std::vector<float> p(n), pre(n), suf(n);
  for (size_t i = 0; i < n; ++i) p[i] = glm::dot(xz(path[i].fielder) - start, dir);
  pre[0] = p[0];
  for (size_t i = 1; i < n; ++i) pre[i] = std::min(pre[i - 1], p[i]);
  suf[n - 1] = p[n - 1];
  for (size_t i = n - 1; i-- > 0;) suf[i] = std::min(suf[i + 1], p[i]);
  float best = 0.0f;
  for (size_t i = 0; i < n; ++i) best = std::max(best, std::min(p[i] - pre[i], p[i] - suf[i]));
  return best;
}

CatchResult simulateCatch(const Launch& launch, glm::vec3 fielderStart, const CatchParams& params) {
  validate(launch);
  requireFinite(fielderStart, "catch: fielder start");
  requireFinite(params.eyeHeight, "catch: eye height");
  requireFinite(params.catchRadius, "catch: catch radius");
  requireFinite(params.dt, "catch: dt");
  requireFinite(params.maxTime, "catch: max time");
  if (!(params.catchRadius > 0.0f && params.catchRadius <= 5.0f)) throw Error("catch: catch radius must be in (0, 5] m");
  if (!(params.dt > 0.0f && params.dt <= 0.1f)) throw Error("catch: dt must be in (0, 0.1] s");
  if (!(params.maxTime > 0.0f && params.maxTime <= 600.0f)) throw Error("catch: max time must be in (0, 600] s");
  if (params.maxSpeed) {
    requireFinite(*params.maxSpeed, "catch: max speed");
    if (!(*params.maxSpeed > 0.0f)) throw Error("catch: max speed must be > 0 m/s");
  }
  LotFielder lot(params.eyeHeight, params.lot);
  ChapmanFielder chapman(params.eyeHeight, params.chapman);
  const bool useLot = params.strategy == CatchStrategy::LinearOpticalTrajectory;

  CatchResult r;
  BallState ball{launch.from, launchVelocity(launch)};
  glm::vec3 f(fielderStart.x, fielderStart.y, fielderStart.z), fv(0.0f);
  const float dt = params.dt;
  const float h = params.eyeHeight;
  r.minDistance = INFINITY;
  bool engaged = false;
  const int steps = static_cast<int>(std::ceil(params.maxTime / dt));
  r.path.push_back({0.0f, ball.position, f, fv});
  bool done = false;
  for (int i = 0; i < steps && !done; ++i) {
    const float t = i * dt;
    const BallObservation obs{ball.position, ball.velocity, projectileAcceleration(ball.velocity, launch.drag, launch.gravity)};
    if (useLot) {
      fv = lot.desiredVelocity(obs, f, fv);
    } else {
      fv += chapman.acceleration(obs, f, fv) * dt;
    }
    if (!engaged && (useLot ? lot.engaged() : chapman.engaged())) {
      engaged = true;
      r.engageTime = t;
    }
    const float speed = glm::length(fv);
    if (params.maxSpeed && speed > *params.maxSpeed) {
      fv *= *params.maxSpeed / speed;  // speed > maxSpeed > 0
      r.timeAtSpeedLimit += dt;
    }
    r.peakSpeed = std::max(r.peakSpeed, glm::length(fv));
    const BallState nb = stepProjectile(ball, dt, launch.drag, launch.gravity);
    const glm::vec3 nf = f + fv * dt;
    const float eyeY = f.y + h;
    if (engaged) r.minDistance = std::min(r.minDistance, glm::length(nb.position - (nf + glm::vec3(0, h, 0))));
    if (engaged && ball.position.y >= eyeY && nb.position.y < eyeY) {
      const float a = (ball.position.y - eyeY) / (ball.position.y - nb.position.y);  // denominator > 0
      r.crossingTime = t + a * dt;
      r.ballAtCrossing = ball.position + a * (nb.position - ball.position);
      const glm::vec3 fc = f + a * (nf - f);
      r.eyeAtCrossing = fc + glm::vec3(0.0f, h, 0.0f);
      r.closestApproach = glm::length(r.ballAtCrossing - r.eyeAtCrossing);
      r.pathLength += glm::length(fc - f);
      r.path.push_back({r.crossingTime, r.ballAtCrossing, fc, fv});
      r.outcome = r.closestApproach <= params.catchRadius ? CatchOutcome::Caught : CatchOutcome::Missed;
      done = true;
      break;
    }
    r.pathLength += glm::length(nf - f);
    ball = nb;
    f = nf;
    r.path.push_back({t + dt, ball.position, f, fv});
    if (!engaged && ball.position.y < 0.0f && ball.velocity.y < 0.0f) break;  // landed without rising above the eye
  }
  if (!done) {
    r.outcome = engaged ? CatchOutcome::Missed : CatchOutcome::NeverAboveEye;
    r.crossingTime = r.path.back().time;
    r.ballAtCrossing = ball.position;
    r.eyeAtCrossing = f + glm::vec3(0.0f, h, 0.0f);
    r.closestApproach = glm::length(r.ballAtCrossing - r.eyeAtCrossing);
    if (!engaged) {
      for (const CatchSample& s : r.path)
        r.minDistance = std::min(r.minDistance, glm::length(s.ball - (s.fielder + glm::vec3(0, h, 0))));
    }
  }
  if (!std::isfinite(r.minDistance)) r.minDistance = r.closestApproach;
  const float available = std::max(r.crossingTime - r.engageTime, dt);
  r.requiredSpeed = glm::length(xz(r.ballAtCrossing) - xz(fielderStart)) / available;
  r.turnBack = turnBackDistance(r.path, launch.from);
  return r;
}

CatchScenario catchScenario(const std::array<double, 5>& u, float drag, float eyeHeight, const ScenarioRanges& g) {
  auto lerp = [](float a, float b, double t) { return a + (b - a) * static_cast<float>(t); };
  CatchScenario s;
  s.launch.from = glm::vec3(0.0f, g.launchHeight, 0.0f);
  s.launch.speed = lerp(g.minSpeed, g.maxSpeed, u[0]);
  s.launch.elevationDeg = lerp(g.minElevationDeg, g.maxElevationDeg, u[1]);
  s.launch.azimuthDeg = lerp(-180.0f, 180.0f, u[2]);
  s.launch.drag = drag;
  const auto land = descendingCrossing(s.launch, eyeHeight);
  if (!land) throw Error("catch scenario: the launch never comes down through eye height");
  s.landing = glm::vec3(land->position.x, 0.0f, land->position.z);
  const float r = g.maxLandingDistance * std::sqrt(static_cast<float>(u[3]));
  const float th = 6.2831853f * static_cast<float>(u[4]);
  const glm::vec3 off(r * std::sin(th), 0.0f, r * std::cos(th));
  s.fielderStart = s.landing + off;
  if (glm::length(xz(s.fielderStart) - xz(s.launch.from)) < g.minLaunchDistance) s.fielderStart = s.landing - off;
  return s;
}

}  // namespace gp::vision
