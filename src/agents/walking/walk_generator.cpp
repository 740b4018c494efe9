#include "agents/walking/walk_generator.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"
#include "mannequin/ik.h"

namespace gp {

namespace {
bool finite2(glm::vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
constexpr float kClosingTolerance = 0.02f;  // m, a body this near the curve's end stands without a closing step
constexpr float kRateStep = 1.0f / 60.0f;   // cycle s, the interval over which the body's velocity at a footfall is taken
}  // namespace

WalkGenerator::WalkGenerator(std::shared_ptr<const WalkCycle> cycle, WalkGeneratorParams p)
    : cycle_(std::move(cycle)), params_(p) {
  if (!cycle_) throw Error("walk generator: no walk cycle");
  toeJoint_[0] = cycle_->skeleton().joint(Role::LeftToe);
  toeJoint_[1] = cycle_->skeleton().joint(Role::RightToe);
  if (toeJoint_[0] < 0 || toeJoint_[1] < 0) throw Error("walk generator: the walk cycle's skeleton has no toe roles");
  const Skeleton& sk = cycle_->skeleton();
  legs_[0] = limbChain(sk, Limb::LeftLeg);
  legs_[1] = limbChain(sk, Limb::RightLeg);
  std::vector<bool> need(static_cast<size_t>(sk.size()), false);
  for (const TwoBoneChain& c : legs_)
    for (int j : {c.upper, c.mid, c.end})
      for (int k = j; k >= 0; k = sk[k].parent) need[static_cast<size_t>(k)] = true;
  for (int j = 0; j < sk.size(); ++j)
    if (need[static_cast<size_t>(j)]) legJoints_.push_back(j);
  spline_.setParams(params_.spline);
  start({});
}

void WalkGenerator::start(const PlanarFrame& body) {
  const PlanarFrame b{finite2(body.p) ? body.p : glm::vec2(0.0f), wrapAngle(body.yaw)};
  const int x = cycle_->firstFoot();
  planted_ = x;
  walking_ = arriving_ = passed_ = 0;
  stepStart_ = 0.0f;
  duration_ = cycle_->stepPeriod(1 - x);
  elapsed_ = 0.0f;
  anchor_ = b * cycle_->foot(x, 0.0f).planar();
  start_[0] = start_[1] = end_[0] = end_[1] = Offset{};
  centre_ = b.p;
  centreYaw_ = b.yaw;
  pending_.clear();
  target_ = anchor_;
  handV_ = glm::vec2(0.0f);
  handW_ = 0.0f;
  rebuild();
}

void WalkGenerator::rebuild() {
  const float back = std::max(0.25f, cycle_->stepLength());
  std::vector<glm::vec2> pts{centre_ - back * rotateYaw({0, 1}, centreYaw_), centre_};
  for (const auto& d : pending_)
    if (glm::length(d - pts.back()) > 1e-3f) pts.push_back(d);
  spline_.setPoints(std::move(pts));
  targetT_ = 1.0f;
  passed_ = 0;
}

void WalkGenerator::addDestination(glm::vec2 p, int index) {
  if (!finite2(p)) throw Error("walk generator: destination is not finite");
  if (index < -1 || index > static_cast<int>(pending_.size()))
    throw Error("walk generator: destination index " + std::to_string(index) + " out of range");
  pending_.insert(index < 0 ? pending_.end() : pending_.begin() + index, p);
  rebuild();
}

void WalkGenerator::moveDestination(int index, glm::vec2 p) {
  if (!finite2(p)) throw Error("walk generator: destination is not finite");
  if (index < 0 || index >= static_cast<int>(pending_.size()))
    throw Error("walk generator: destination index " + std::to_string(index) + " out of range");
  pending_[static_cast<size_t>(index)] = p;
  rebuild();
}

void WalkGenerator::removeDestination(int index) {
  if (index < 0 || index >= static_cast<int>(pending_.size()))
    throw Error("walk generator: destination index " + std::to_string(index) + " out of range");
  pending_.erase(pending_.begin() + index);
  rebuild();
}

float WalkGenerator::phase() const { return stepStart_ + std::clamp(elapsed_, 0.0f, duration_); }

PlanarFrame WalkGenerator::warped(int foot, float ph, const Offset& o) const {
  const PlanarFrame l = cycle_->foot(foot, ph).planar();
  return {l.p + o.p, wrapAngle(l.yaw + o.yaw)};
}

void WalkGenerator::weights(float el, float& wOld, float& wNew) const {
  wOld = 1.0f;
  wNew = 0.0f;
  if (!walking_) return;
  const int b = 1 - planted_;
  el = std::clamp(el, 0.0f, duration_);
  const float ph = stepStart_ + el;
  float ds = cycle_->toePath(b, stepStart_, ph);
  float de = cycle_->toePath(b, ph, stepStart_ + duration_);
  if (ds + de < 1e-6f) {  // a foot that does not move: fall back to time
    ds = el / std::max(duration_, 1e-6f);
    de = 1.0f - ds;
  }
  if (ds < de) {
    wOld = (de - ds) / (de + ds);
    wNew = 0.0f;
  } else {
    wOld = 0.0f;
    wNew = (ds - de) / (de + ds);
  }
}

WalkGenerator::Offset WalkGenerator::offset(int foot, float el) const {
  float wo, wn;
  weights(el, wo, wn);
  return blend(foot, wo, wn);
}

WalkGenerator::Offset WalkGenerator::blend(int foot, float wo, float wn) const {
  return {start_[foot].p * wo + end_[foot].p * wn, start_[foot].yaw * wo + end_[foot].yaw * wn};
}

void WalkGenerator::plan() {
  const int a = planted_, b = 1 - a;
  const float land = stepStart_ + duration_;
  const float sl = cycle_->stepLength() * transforms_.extentLength;
  const float side = 0.5f * cycle_->stepVector(b).x;
  const float toeOut = cycle_->foot(b, land).yaw;
  // diff for a footfall, split half and half so that the landing foot meets it exactly: the
  // planted foot's warp is minus half of it (p, yaw), the moving foot's plus half.
  const PlanarFrame la = cycle_->foot(a, land).planar(), lb = cycle_->foot(b, land).planar();
  auto diff = [&](const PlanarFrame& footfall) {
    const PlanarFrame q = anchor_.inverse() * footfall;
    const float dyaw = wrapAngle(la.yaw - lb.yaw + q.yaw);
    return Offset{la.p - lb.p + rotateYaw(q.p, la.yaw - 0.5f * dyaw), dyaw};
  };
  if (arriving_ == 1) {
    // The closing step: the arriving step put the leading foot at the curve's end with the body
    // still behind it, between the feet. People stop by bringing the trailing foot up, which
    // carries the body over the end, where it was asked to stand. The footfall is placed where the
    // warp below leaves the body on the end: the body at the landing is the planted foot's frame
    // less that foot's warp, which moves by half of any change of the footfall.
    const glm::vec2 goal = centre_;
    if (glm::length(goal - body().p) < kClosingTolerance) {  // there already: stand
      walking_ = arriving_ = 0;
      return;
    }
    target_ = {centre_ + rotateYaw({side, 0.0f}, centreYaw_), wrapAngle(centreYaw_ + toeOut)};
    for (int it = 0; it < 4; ++it) {
      const Offset d = diff(target_);
      const glm::vec2 err = goal - (anchor_ * warped(a, land, {-0.5f * d.p, -0.5f * d.yaw}).inverse()).p;
      if (glm::length(err) < 1e-4f) break;
      target_.p += 2.0f * err;
    }
    arriving_ = 2;
  } else {
    const PlannedStep ps = planStep(spline_, targetT_, sl, side, toeOut, params_.planner);
    if (ps.atEnd && glm::length(ps.centre - centre_) < 0.1f * sl) {
      // Already there: stand.
      walking_ = 0;
      pending_.clear();
      return;
    }
    while (passed_ + 2 <= static_cast<int>(spline_.maxParameter()) && ps.t >= static_cast<float>(passed_ + 2) - 1e-3f &&
           !pending_.empty()) {
      pending_.erase(pending_.begin());
      ++passed_;
    }
    if (ps.atEnd) pending_.clear();
    target_ = ps.foot;
    targetT_ = ps.t;
    centre_ = ps.centre;
    centreYaw_ = curveYaw(spline_, ps.t);
    arriving_ = ps.atEnd ? 1 : 0;
  }
  const Offset d = diff(target_);
  end_[a] = {-0.5f * d.p, -0.5f * d.yaw};
  end_[b] = {0.5f * d.p, 0.5f * d.yaw};
}

void WalkGenerator::land() {
  const int a = planted_, b = 1 - a;
  const float ph = stepStart_ + duration_;
  // The body's velocity (and yaw rate) just before the footfall, from the old planted foot.
  const float dl = std::min(kRateStep, 0.5f * duration_);
  const PlanarFrame a1 = plantedBody(duration_), a0 = plantedBody(duration_ - dl);
  anchor_ = anchor_ * warped(a, ph, end_[a]).inverse() * warped(b, ph, end_[b]);
  planted_ = b;
  float s = std::fmod(ph, cycle_->period());
  if (s < 0) s += cycle_->period();
  stepStart_ = s;
  duration_ = cycle_->stepPeriod(a);
  elapsed_ = 0.0f;
  start_[0] = end_[0];
  start_[1] = end_[1];
  // ... and just after it, from the new one: their difference is eased out after the footfall.
  const float dn = std::min(kRateStep, 0.5f * duration_);
  const PlanarFrame b0 = plantedBody(0.0f), b1 = plantedBody(dn);
  handV_ = (a1.p - a0.p) / dl - (b1.p - b0.p) / dn;
  handW_ = wrapAngle(a1.yaw - a0.yaw) / dl - wrapAngle(b1.yaw - b0.yaw) / dn;
  // A change beyond a walk's (a foot teleported by a degenerate clip) is not carried on.
  if (!finite2(handV_) || glm::length(handV_) > 5.0f) handV_ = glm::vec2(0.0f);
  if (!std::isfinite(handW_) || std::fabs(handW_) > 10.0f) handW_ = 0.0f;
}

PlanarFrame WalkGenerator::plantedBody(float el) const {
  const int a = planted_;
  return anchor_ * warped(a, stepStart_ + std::clamp(el, 0.0f, duration_), offset(a, el)).inverse();
}

PlanarFrame WalkGenerator::bodyAt(const Offset o[2], PlanarFrame* planted) const {
  const int a = planted_;
  PlanarFrame bd = anchor_ * warped(a, phase(), o[a]).inverse();
  if (planted) *planted = bd;
  const float h = std::min(std::clamp(std::isfinite(params_.handOver) ? params_.handOver : 0.0f, 0.0f, 0.2f), 0.25f * duration_);
  const float el = std::clamp(elapsed_, 0.0f, duration_);
  if (!walking_ || h <= 0.0f || el >= h) return bd;
  // The change of velocity at the footfall, eased out: c(el) = w(el) el dv with w from 1 to 0
  // (smoothstep), so c and its rate are dv at the footfall and 0 at h - the body's velocity is
  // continuous at both ends and it ends on the new planted foot's body.
  const float x = el / h;
  const float w = 1.0f - x * x * (3.0f - 2.0f * x);
  bd.p += w * el * handV_;
  bd.yaw = wrapAngle(bd.yaw + w * el * handW_);
  return bd;
}

PlanarFrame WalkGenerator::body() const {
  Offset o[2];
  o[planted_] = offset(planted_);  // bodyAt reads only the planted foot's
  return bodyAt(o);
}

void WalkGenerator::advance(float dt, WalkFrame& out) {
  if (!std::isfinite(dt) || dt < 0) dt = 0.0f;
  out.landed = -1;
  if (!walking_ && !pending_.empty()) {
    walking_ = 1;
    plan();
  }
  if (walking_) {
    elapsed_ += dt * transforms_.speedModifier;
    while (walking_ && elapsed_ >= duration_) {
      const float rest = elapsed_ - duration_;
      out.landed = 1 - planted_;
      land();
      if (arriving_ == 2 || (arriving_ == 1 && !pending_.empty())) {
        // Stood (after the closing step), or new destinations came during the arriving step.
        walking_ = 0;
        arriving_ = 0;
      } else {
        plan();
        elapsed_ = walking_ ? std::min(rest, 0.999f * duration_) : 0.0f;
      }
    }
  }
  if (!walking_) {  // a body that stood has no velocity to carry into its next first step
    handV_ = glm::vec2(0.0f);
    handW_ = 0.0f;
  }
  frame(out);
}

void WalkGenerator::frame(WalkFrame& out) const {
  const Skeleton& s = cycle_->skeleton();
  const float ph = phase();
  const int a = planted_, b = 1 - a;
  float wo, wn;
  weights(elapsed_, wo, wn);
  const Offset o[2] = {blend(0, wo, wn), blend(1, wo, wn)};
  PlanarFrame still;  // the body the planted foot gives, without the hand-over's easing
  const PlanarFrame bd = bodyAt(o, &still);
  // The planted foot stays still in the world while the body eases after a footfall: its target
  // is moved by the easing's inverse (the legs take up the few millimetres).
  const PlanarFrame keep = bd.inverse() * still;
  out.root.rotation = glm::angleAxis(bd.yaw, glm::vec3(0, 1, 0));
  out.root.translation = glm::vec3(bd.p.x, -cycle_->floorY(), bd.p.y);
  out.planted = a;
  out.walking = walking_ != 0;
  cycle_->pose(ph, out.pose);
  // The legs reach the cycle's foot tracks (closed in foot space, see WalkCycle), warped.
  const float floor = cycle_->floorY();
  const bool lift = walking_ && (transforms_.extentHeight != 1.0f || transforms_.peak >= 0.0f);
  // Forward kinematics of the legs' joints only (all the two-bone IK reads), into a buffer kept
  // per thread: one pass serves both legs, each solve updating its own leg's joints.
  thread_local std::vector<RigidTransform> world;
  world.resize(static_cast<size_t>(s.size()));
  for (int j : legJoints_) {
    const size_t J = static_cast<size_t>(j);
    const RigidTransform local{out.pose.rotation[J], out.pose.translation[J]};
    const int parent = s[j].parent;
    world[J] = parent < 0 ? local : world[static_cast<size_t>(parent)] * local;
  }
  for (int f = 0; f < 2; ++f) {
    const FootFrame ft = cycle_->foot(f, ph);
    float dy = 0.0f;
    if (lift && f == b) {
      const float u = std::clamp(elapsed_ / std::max(duration_, 1e-6f), 0.0f, 1.0f);
      const float h = std::max(0.0f, ft.sole - floor);
      const float us = shiftPeakFraction(u, cycle_->naturalPeak(b), transforms_.peak);
      dy = extendHeight(cycle_->foot(b, stepStart_ + us * duration_).sole - floor, transforms_.extentHeight) - h;
    }
    // The ankle goes where the foot, turned to its track's orientation, puts the toe (the point
    // Ground keeps still) on the warped toe track.
    glm::quat rot = glm::normalize(glm::angleAxis(o[f].yaw, glm::vec3(0, 1, 0)) * ft.rotation);
    glm::vec3 toeT = ft.toe + glm::vec3(o[f].p.x, dy, o[f].p.y);
    if (f == a) {
      const glm::vec2 k = keep.apply({toeT.x, toeT.z});
      toeT = {k.x, toeT.y, k.y};
      rot = glm::normalize(glm::angleAxis(keep.yaw, glm::vec3(0, 1, 0)) * rot);
    }
    const glm::vec3 ankleT = toeT - rot * out.pose.translation[static_cast<size_t>(toeJoint_[f])];
    solveTwoBone(s, legs_[f], out.pose, world, ankleT, std::nullopt, rot);
  }
}

void WalkGenerator::save(StateWriter& w) const {
  w.pod(planted_);
  w.pod(walking_);
  w.pod(arriving_);
  w.pod(passed_);
  w.pod(stepStart_);
  w.pod(duration_);
  w.pod(elapsed_);
  w.pod(targetT_);
  w.pod(centre_);
  w.pod(centreYaw_);
  w.pod(anchor_);
  w.pod(target_);
  w.pod(handV_);
  w.pod(handW_);
  w.pod(start_);
  w.pod(end_);
  w.pod(transforms_);
  const auto& pts = spline_.points();
  w.pod(static_cast<uint32_t>(pending_.size()));
  w.raw(pending_.data(), pending_.size() * sizeof(glm::vec2));
  w.pod(static_cast<uint32_t>(pts.size()));
  w.raw(pts.data(), pts.size() * sizeof(glm::vec2));
}

void WalkGenerator::load(StateReader& r) {
  WalkGenerator g = *this;  // read into a copy: a bad blob changes nothing
  r.pod(g.planted_);
  r.pod(g.walking_);
  r.pod(g.arriving_);
  r.pod(g.passed_);
  r.pod(g.stepStart_);
  r.pod(g.duration_);
  r.pod(g.elapsed_);
  r.pod(g.targetT_);
  r.pod(g.centre_);
  r.pod(g.centreYaw_);
  r.pod(g.anchor_);
  r.pod(g.target_);
  r.pod(g.handV_);
  r.pod(g.handW_);
  r.pod(g.start_);
  r.pod(g.end_);
  r.pod(g.transforms_);
  auto vec = [&](std::vector<glm::vec2>& v) {
    const auto n = r.pod<uint32_t>();
    if (n > 100000) throw Error("walk generator state: " + std::to_string(n) + " points is too many");
    v.resize(n);
    r.raw(v.data(), n * sizeof(glm::vec2));
    for (const auto& p : v)
      if (!finite2(p)) throw Error("walk generator state: a point is not finite");
  };
  std::vector<glm::vec2> pts;
  vec(g.pending_);
  vec(pts);
  const float fl[] = {g.stepStart_, g.duration_, g.elapsed_, g.targetT_, g.centre_.x, g.centre_.y, g.centreYaw_,
                      g.anchor_.p.x, g.anchor_.p.y, g.anchor_.yaw, g.target_.p.x, g.target_.p.y, g.target_.yaw,
                      g.handV_.x, g.handV_.y, g.handW_};
  for (float v : fl)
    if (!std::isfinite(v)) throw Error("walk generator state: a value is not finite");
  if ((g.planted_ != 0 && g.planted_ != 1) || !(g.duration_ > 0))
    throw Error("walk generator state: planted foot or step duration out of range");
  g.transforms_ = g.transforms_.clamped();
  g.spline_.setPoints(std::move(pts));
  *this = std::move(g);
}

}  // namespace gp
