#include "agents/walking/walk_generator.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"
#include "mannequin/ik.h"

namespace gp {

namespace {
bool finite2(glm::vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
constexpr float kClosingTolerance = 0.02f;  // m, a body this near the curve's end stands without a closing step
}  // namespace

WalkGenerator::WalkGenerator(std::shared_ptr<const WalkCycle> cycle, WalkGeneratorParams p)
    : cycle_(std::move(cycle)), params_(p) {
  if (!cycle_) throw Error("walk generator: no walk cycle");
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

void WalkGenerator::weights(float& wOld, float& wNew) const {
  wOld = 1.0f;
  wNew = 0.0f;
  if (!walking_) return;
  const int b = 1 - planted_;
  float ds = cycle_->toePath(b, stepStart_, phase());
  float de = cycle_->toePath(b, phase(), stepStart_ + duration_);
  if (ds + de < 1e-6f) {  // a foot that does not move: fall back to time
    ds = elapsed_ / std::max(duration_, 1e-6f);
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

WalkGenerator::Offset WalkGenerator::offset(int foot) const {
  float wo, wn;
  weights(wo, wn);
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
  anchor_ = anchor_ * warped(a, ph, end_[a]).inverse() * warped(b, ph, end_[b]);
  planted_ = b;
  float s = std::fmod(ph, cycle_->period());
  if (s < 0) s += cycle_->period();
  stepStart_ = s;
  duration_ = cycle_->stepPeriod(a);
  elapsed_ = 0.0f;
  start_[0] = end_[0];
  start_[1] = end_[1];
}

PlanarFrame WalkGenerator::body() const {
  const int a = planted_;
  return anchor_ * warped(a, phase(), offset(a)).inverse();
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
  frame(out);
}

void WalkGenerator::frame(WalkFrame& out) const {
  const Skeleton& s = cycle_->skeleton();
  const float ph = phase();
  const int a = planted_, b = 1 - a;
  const Offset o[2] = {offset(0), offset(1)};
  const PlanarFrame bd = anchor_ * warped(a, ph, o[a]).inverse();
  out.root.rotation = glm::angleAxis(bd.yaw, glm::vec3(0, 1, 0));
  out.root.translation = glm::vec3(bd.p.x, -cycle_->floorY(), bd.p.y);
  out.planted = a;
  out.walking = walking_ != 0;
  cycle_->pose(ph, out.pose);
  const auto fk = forwardKinematics(s, out.pose);
  const float floor = cycle_->floorY();
  const bool lift = walking_ && (transforms_.extentHeight != 1.0f || transforms_.peak >= 0.0f);
  for (int f = 0; f < 2; ++f) {
    const int ankle = s.joint(f == 0 ? Role::LeftFoot : Role::RightFoot);
    const int toe = s.joint(f == 0 ? Role::LeftToe : Role::RightToe);
    const glm::vec3 a0 = fk[static_cast<size_t>(ankle)].translation, t0 = fk[static_cast<size_t>(toe)].translation;
    float dy = 0.0f;
    if (lift && f == b) {
      const float u = std::clamp(elapsed_ / std::max(duration_, 1e-6f), 0.0f, 1.0f);
      const float h = std::max(0.0f, cycle_->foot(b, ph).sole - floor);
      const float us = shiftPeakFraction(u, cycle_->naturalPeak(b), transforms_.peak);
      dy = extendHeight(cycle_->foot(b, stepStart_ + us * duration_).sole - floor, transforms_.extentHeight) - h;
    }
    const glm::quat r = glm::angleAxis(o[f].yaw, glm::vec3(0, 1, 0));
    const glm::vec3 toeT = t0 + glm::vec3(o[f].p.x, dy, o[f].p.y);
    const glm::vec3 ankleT = toeT + r * (a0 - t0);
    solveLimb(s, out.pose, f == 0 ? Limb::LeftLeg : Limb::RightLeg, ankleT, std::nullopt,
              glm::normalize(r * fk[static_cast<size_t>(ankle)].rotation));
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
                      g.anchor_.p.x, g.anchor_.p.y, g.anchor_.yaw, g.target_.p.x, g.target_.p.y, g.target_.yaw};
  for (float v : fl)
    if (!std::isfinite(v)) throw Error("walk generator state: a value is not finite");
  if ((g.planted_ != 0 && g.planted_ != 1) || !(g.duration_ > 0))
    throw Error("walk generator state: planted foot or step duration out of range");
  g.transforms_ = g.transforms_.clamped();
  g.spline_.setPoints(std::move(pts));
  *this = std::move(g);
}

}  // namespace gp
