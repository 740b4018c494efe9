#include "agents/attention/attention_manager.h"

#include <algorithm>
#include <cmath>

#include "agents/attention/peripheral_vision.h"
#include "agents/attention/scene_requests.h"
#include "agents/timeline.h"
#include "world/scene_params.h"
#include "world/vision/occlusion_test.h"
#include "world/vision/oriented_box.h"
#include "world/vision/periphery.h"

namespace gp {

namespace {
constexpr double kLocalDistance = 10.0;      // m: a local direction is fixated this far away
constexpr double kRandomLocationDistance = 5.0;  // m: distance of a random-location look
constexpr double kSearchCheckInterval = 0.2; // s: a scan stops this often to search the periphery
constexpr double kNeverEnds = 1e9;           // s: a scan look ends when the scan arrives
constexpr int kMaxChoicesPerFrame = 8;       // rejected choices tried again in the same frame

glm::vec3 rotateYaw(glm::vec3 v, double yawDeg) {
  const double r = glm::radians(yawDeg);
  const float c = static_cast<float>(std::cos(r)), s = static_cast<float>(std::sin(r));
  return glm::vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
}
// Yaw (from +z towards +x) and pitch (up) of a direction, degrees.
void anglesOf(glm::vec3 d, double& yaw, double& pitch) {
  yaw = glm::degrees(std::atan2(static_cast<double>(d.x), static_cast<double>(d.z)));
  pitch = glm::degrees(std::atan2(static_cast<double>(d.y), std::hypot(static_cast<double>(d.x), static_cast<double>(d.z))));
}
glm::vec3 dirOf(double yaw, double pitch) {
  const double y = glm::radians(yaw), p = glm::radians(pitch);
  return glm::vec3(static_cast<float>(std::cos(p) * std::sin(y)), static_cast<float>(std::sin(p)),
                   static_cast<float>(std::cos(p) * std::cos(y)));
}
double wrap180(double a) {
  while (a > 180) a -= 360;
  while (a <= -180) a += 360;
  return a;
}
// A look length with the given mean and standard deviation (s): log-normal, so it is always
// positive and its mean and sd are exactly the ones asked for; never shorter than one frame.
double lookLength(RandomStream& rng, double mean, double sd, double dt) {
  double len = mean;
  if (sd > 0) {
    const double s2 = std::log(1.0 + (sd * sd) / (mean * mean));
    const double mu = std::log(mean) - 0.5 * s2;
    len = std::exp(rng.normal(mu, std::sqrt(s2)));
  }
  return std::max(len, dt);
}
template <class T>
void saveVec(StateWriter& w, const std::vector<T>& v) { saveValue(w, v); }
template <class T>
void loadVec(StateReader& r, std::vector<T>& v) { loadValue(r, v); }

vision::OrientedBox boxOf(const PhysicalObject& o) {
  glm::vec3 h = glm::max(o.halfExtents(), glm::vec3(1e-3f));
  return vision::OrientedBox{*o.position.ptr(), glm::normalize(*o.orientation.ptr()), h};
}
}  // namespace

const char* lookSourceName(LookSource s) {
  static const char* names[] = {"none", "immediate", "monitor", "search", "undirected_forward", "undirected_object", "undirected_random"};
  return names[static_cast<int>(s)];
}

glm::vec3 bodyForward(const Actor& a) {
  const double y = glm::radians(static_cast<double>(a.yawDeg()));
  return glm::vec3(static_cast<float>(std::sin(y)), 0.0f, static_cast<float>(std::cos(y)));
}

namespace {
template <class T>
const Comm<T>* commIn(const CommBundle* b, const char* name) {
  if (!b) return nullptr;
  const CommBase* c = b->find(name);
  return c && c->type() == typeid(T) ? static_cast<const Comm<T>*>(c) : nullptr;
}
}  // namespace

GazeSource::GazeSource(const Actor& a)
    : actor_(&a),
      eyes_(commIn<glm::vec3>(a.bundle().findChild("body"), "eyes")),
      gazeDir_(commIn<glm::vec3>(a.bundle().findChild("body"), "gaze_dir")),
      fixation_(commIn<glm::vec3>(a.bundle().findChild("gaze"), "fixation")) {}

glm::vec3 GazeSource::eye() const {
  if (eyes_ && eyes_->hasValue()) return *eyes_->ptr();
  return *actor_->body().position.ptr() + glm::vec3(0.0f, kEyeHeight, 0.0f);
}

glm::vec3 GazeSource::gazeDir() const {
  if (gazeDir_ && gazeDir_->hasValue()) {
    const glm::vec3 d = *gazeDir_->ptr();
    if (glm::length(d) > 1e-6f) return glm::normalize(d);
  }
  if (fixation_ && fixation_->hasValue()) {
    const glm::vec3 d = *fixation_->ptr() - eye();
    if (glm::length(d) > 1e-6f) return glm::normalize(d);
  }
  return bodyForward(*actor_);
}

glm::vec3 eyePosition(const Actor& a) {
  if (const CommBundle* body = a.bundle().findChild("body"))
    if (const Comm<glm::vec3>* c = commIn<glm::vec3>(body, "eyes"); c && c->hasValue()) return *c->ptr();
  return *a.body().position.ptr() + glm::vec3(0.0f, kEyeHeight, 0.0f);
}

glm::vec3 gazeDirection(const Actor& a) {
  if (const Comm<glm::vec3>* c = commIn<glm::vec3>(a.bundle().findChild("body"), "gaze_dir"); c && c->hasValue()) {
    const glm::vec3 d = *c->ptr();
    if (glm::length(d) > 1e-6f) return glm::normalize(d);
  }
  if (const Comm<glm::vec3>* c = commIn<glm::vec3>(a.bundle().findChild("gaze"), "fixation"); c && c->hasValue()) {
    const glm::vec3 d = *c->ptr() - eyePosition(a);
    if (glm::length(d) > 1e-6f) return glm::normalize(d);
  }
  return bodyForward(a);
}

GazeComms GazeComms::of(CommBundle& g, glm::vec3 fix) {
  return GazeComms{
      g.addContinuous<double>("head_yaw", 0.0, {"head yaw relative to the body, deg (+ towards the actor's left)", -90, 90}),
      g.addContinuous<double>("head_pitch", 0.0, {"head pitch relative to the body, deg (+ up)", -60, 60}),
      g.addContinuous<double>("shoulder_yaw", 0.0, {"torso twist relative to the pelvis, deg", -45, 45}),
      g.addContinuous<glm::vec3>("fixation", fix, {"world point the eyes fixate, m"}),
      g.addContinuous<bool>("eyes_on_target", false, {"the eyes fixate `fixation` (else straight ahead in the head)"}),
      g.addContinuous<int>("focus_kind", 0, {"focus of attention: 0 none, 1 object, 2 location, 3 local", 0, 3}),
      g.addContinuous<int>("focus_object", -1, {"object index of the focus, or -1"}),
      g.addContinuous<glm::vec3>("focus_point", glm::vec3(0.0f), {"location (world, m) or local direction of the focus"}),
      g.addContinuous<int>("look", 0, {"0 none, 1 glance, 2 gaze", 0, 2}),
      g.addContinuous<int>("look_source", 0, {"0 none, 1 immediate, 2 monitor, 3 search, 4-6 undirected forward/object/random", 0, 6}),
      g.addContinuous<std::vector<int32_t>>("aware", std::vector<int32_t>{}, {"object indices the actor is aware of, sorted"}),
      g.addContinuous<int>("look_count", 0, {"looks started since frame 0"}),
      g.addContinuous<double>("look_length", 0.0, {"length chosen for the current look, s"}),
  };
}

AttentionManager::AttentionManager(Actor& actor, World& world, EventLog& log)
    : Agent("attention." + actor.id()),
      actor_(actor),
      gazeSrc_(actor),
      world_(world),
      log_(log),
      channel_(RequestChannel::of(actor.bundle().child("requests"))),
      gaze_(GazeComms::of(actor.bundle().child("gaze"), eyePosition(actor) + bodyForward(actor) * 10.0f)),
      searchActive_(actor.bundle().child("search").addContinuous<bool>("active", false, {"a search is under way"})),
      searchDestination_(actor.bundle().child("search").addContinuous<glm::vec3>(
          "destination", glm::vec3(0.0f), {"the latest search destination (world, m), for the walking agents"})),
      searchDestinations_(actor.bundle().child("search").addContinuous<int>("destinations", 0, {"search destinations chosen so far"})) {
  channel_.in.subscribe(*this);
  for (const ParamSpec& p : kAttentionParams) paramComms_.push_back(&actor.attention().comm(p.name));
}

void AttentionManager::reset() {
  gazeSrc_ = GazeSource(actor_);  // every agent's comms exist by now
  pending_.clear();
  monitors_.clear();
  look_ = Look{};
  gazeCtl_.state() = GazeController::State{};
  search_ = SearchState{};
  searched_.clear();
  aware_.clear();
  notices_.clear();
  lookCount_ = 0;
  immediateThisFrame_ = 0;
}

void AttentionManager::saveState(StateWriter& w) const {
  saveVec(w, pending_);
  monitors_.save(w);
  w.pod(look_);
  w.pod(gazeCtl_.state());
  w.pod(search_);
  saveVec(w, searched_);
  saveVec(w, aware_);
  w.pod(lookCount_);
}

void AttentionManager::loadState(StateReader& r) {
  loadVec(r, pending_);
  monitors_.load(r);
  r.pod(look_);
  r.pod(gazeCtl_.state());
  r.pod(search_);
  loadVec(r, searched_);
  loadVec(r, aware_);
  r.pod(lookCount_);
}

void AttentionManager::paramChanged(CommBase& c) {
  if (&c == &channel_.in && channel_.in.ptr()->kind != AttentionRequest::None) pending_.push_back(*channel_.in.ptr());
}

AttentionManager::Params AttentionManager::params() const {
  auto d = [this](size_t i) { return *static_cast<const Comm<double>*>(paramComms_[i])->ptr(); };
  auto idx = [](const char* n) {
    for (size_t i = 0; i < std::size(kAttentionParams); ++i)
      if (std::string_view(kAttentionParams[i].name) == n) return i;
    return size_t(0);
  };
  static const size_t iLook = idx("look_forward"), iPref = idx("preferred_gaze_angle"), iMaint = idx("maintain_gaze_angle"),
                      iGc = idx("glance_at_centre"), iGs = idx("glance_at_surroundings"), iGm = idx("glance_length_mean"),
                      iGsd = idx("glance_length_sd"), iZm = idx("gaze_length_mean"), iZsd = idx("gaze_length_sd"),
                      iSpeed = idx("head_rotation_speed"), iHy = idx("head_threshold_yaw"), iHp = idx("head_threshold_pitch"),
                      iSy = idx("shoulder_threshold_yaw"), iKh = idx("keep_head_still"), iKs = idx("keep_shoulders_still"),
                      iMe = idx("move_eyes_probability"), iDir = idx("default_direction"), iRad = idx("perception_radius"),
                      iRe = idx("occlusion_retest_interval"), iSharp = idx("sharp_velocity_change"),
                      iScan = idx("search_scan_speed"), iRnd = idx("random_location_probability"),
                      iFail = idx("look_around_failures");
  Params p;
  p.lookForward = d(iLook);
  p.preferredAngle = d(iPref);
  p.maintainAngle = d(iMaint);
  p.glanceCentre = d(iGc);
  p.glanceSurround = d(iGs);
  p.glanceMean = d(iGm);
  p.glanceSd = d(iGsd);
  p.gazeMean = d(iZm);
  p.gazeSd = d(iZsd);
  p.moveEyes = d(iMe);
  p.radius = d(iRad);
  p.retest = d(iRe);
  p.sharp = d(iSharp);
  p.scanSpeed = d(iScan);
  p.randomLocation = d(iRnd);
  p.failures = *static_cast<const Comm<int>*>(paramComms_[iFail])->ptr();
  p.defaultDir = *static_cast<const Comm<glm::vec3>*>(paramComms_[iDir])->ptr();
  if (glm::length(p.defaultDir) < 1e-6f) p.defaultDir = glm::vec3(0, 0, 1);
  p.limits.headSpeed = d(iSpeed);
  p.limits.headThresholdYaw = d(iHy);
  p.limits.headThresholdPitch = d(iHp);
  p.limits.shoulderThresholdYaw = d(iSy);
  p.limits.keepHeadStill = *static_cast<const Comm<bool>*>(paramComms_[iKh])->ptr();
  p.limits.keepShouldersStill = *static_cast<const Comm<bool>*>(paramComms_[iKs])->ptr();
  return p;
}

void AttentionManager::notify(const AttentionRequest& r, RequestStatus::Kind k, EventReason why, int32_t object) {
  RequestStatus s;
  s.requester = r.requester;
  s.id = r.id;
  s.object = object;
  s.status = k;
  s.reason = why;
  notices_.push_back(s);
}

void AttentionManager::event(EventType t, EventReason why, int32_t object, double value) {
  log_.add(Event{t, why, static_cast<int32_t>(actor_.body().index()), object, value});
}

double AttentionManager::forwardDistance(glm::vec3 p) const {
  const glm::vec3 d = p - *actor_.body().position.ptr();
  return static_cast<double>(glm::dot(glm::vec3(d.x, 0, d.z), forward_));
}

void AttentionManager::addAware(int32_t object) {
  if (object < 0 || static_cast<uint32_t>(object) == actor_.body().index()) return;
  auto it = std::lower_bound(aware_.begin(), aware_.end(), object);
  if (it == aware_.end() || *it != object) aware_.insert(it, object);
}

bool AttentionManager::occluded(int32_t object, glm::vec3 eye) const {
  const PhysicalObject& t = world_.object(static_cast<uint32_t>(object));
  // Only occluders near the line of sight can hide the target: ask the spatial grid for those
  // within reach of the segment's midpoint, so the cost does not grow with the world.
  const glm::vec3 c = t.centre();
  const glm::vec3 mid = 0.5f * (eye + c);
  const float reach = 0.5f * glm::length(glm::vec2(c.x - eye.x, c.z - eye.z)) + t.footprintRadius();
  std::vector<vision::OrientedBox> occ;
  world_.within(mid, reach, [&](const PhysicalObject& o) {
    if (&o != &t && &o != &actor_.body() && *o.occluding.ptr()) occ.push_back(boxOf(o));
  });
  if (occ.empty()) return false;
  try {
    return vision::testOcclusion(eye, vision::occlusionTargetFromBox(boxOf(t), eye), occ).occluded;
  } catch (const Error&) {
    return false;  // an eye inside the target's footprint: nothing can be between
  }
}

glm::vec3 AttentionManager::targetPoint(const Look& l) const {
  const glm::vec3 eye = gazeSrc_.eye();
  const double bodyYaw = actor_.yawDeg();
  if (l.scan) return eye + dirOf(bodyYaw + l.scanYaw, 0.0) * static_cast<float>(kLocalDistance);
  switch (l.target) {
    case AttentionRequest::Object: {
      if (l.falseObject) return l.falsePosition;
      glm::vec3 c = world_.object(static_cast<uint32_t>(l.object)).centre();
      if (l.keepAngle) c.y = l.fixY;
      return c;
    }
    case AttentionRequest::Location: return l.point;
    case AttentionRequest::Local: {
      glm::vec3 d = glm::normalize(l.point);
      double y, p;
      anglesOf(d, y, p);
      if (l.keepAngle) p = l.fixY;  // fixY holds the kept pitch for local looks
      return eye + rotateYaw(dirOf(y, p), bodyYaw) * static_cast<float>(kLocalDistance);
    }
    default: return eye + forward_ * static_cast<float>(kLocalDistance);
  }
}

AttentionManager::Outcome AttentionManager::process(const AttentionRequest& r, LookSource src, const Params& p,
                                                    const FrameContext& ctx, bool notifyRequester) {
  auto reject = [&](EventReason why) {
    if (notifyRequester) notify(r, RequestStatus::Rejected, why, r.object);
    event(EventType::RequestRejected, why, r.target == AttentionRequest::Object ? r.object : -1);
    return Outcome::Rejected;
  };
  const glm::vec3 eye = gazeSrc_.eye();
  Look l;
  l.active = 1;
  l.source = src;
  l.target = r.target;
  l.object = r.target == AttentionRequest::Object ? r.object : -1;
  l.point = r.point;
  l.requester = r.requester;
  l.requestId = r.id;
  l.immediate = src == LookSource::Immediate;
  if (r.target == AttentionRequest::Object) {
    if (r.object < 0 || static_cast<size_t>(r.object) >= world_.size() ||
        static_cast<uint32_t>(r.object) == actor_.body().index())
      return reject(EventReason::UnknownObject);
    const glm::vec3 c = world_.object(static_cast<uint32_t>(r.object)).centre();
    if (r.hasMinDistance && forwardDistance(c) < r.minDistance) return reject(EventReason::TooNear);
    if (occluded(r.object, eye)) return reject(EventReason::Occluded);
  } else if (r.target == AttentionRequest::Location) {
    if (r.hasMinDistance && forwardDistance(r.point) < r.minDistance) return reject(EventReason::TooNear);
  } else if (r.target == AttentionRequest::Local) {
    if (glm::length(r.point) < 1e-6f) return reject(EventReason::UnknownObject);
  } else {
    return reject(EventReason::UnknownObject);
  }
  // Preferred vertical gaze angle (Figure 4.8), kept with the actor's probability when possible.
  if (rng_.chance(p.maintainAngle)) {
    if (r.target == AttentionRequest::Local) {
      l.keepAngle = 1;
      l.fixY = static_cast<float>(p.preferredAngle);
    } else if (r.target == AttentionRequest::Object) {
      const PhysicalObject& o = world_.object(static_cast<uint32_t>(r.object));
      const glm::vec3 c = o.centre();
      const double horiz = std::hypot(static_cast<double>(c.x - eye.x), static_cast<double>(c.z - eye.z));
      const double y = eye.y + std::tan(glm::radians(p.preferredAngle)) * horiz;
      const vision::OrientedBox b = boxOf(o);
      if (y >= b.bottomY() && y <= b.topY()) {
        l.keepAngle = 1;
        l.fixY = static_cast<float>(y);
      }
    }
  }
  // Keep head still: a target beyond the eyes' reach cannot be looked at.
  if (p.limits.keepHeadStill) {
    double yaw, pitch;
    anglesOf(targetPoint(l) - eye, yaw, pitch);
    if (!gazeCtl_.withinEyes(wrap180(yaw - actor_.yawDeg()), pitch, p.limits)) return reject(EventReason::HeadMustStayStill);
  }
  l.glance = r.glance >= 0 ? r.glance != 0 : rng_.chance(src == LookSource::UndirectedForward ? p.glanceCentre : p.glanceSurround);
  const double len = l.glance ? lookLength(rng_, p.glanceMean, p.glanceSd, ctx.dt) : lookLength(rng_, p.gazeMean, p.gazeSd, ctx.dt);
  l.moveEyes = r.moveEyes >= 0 ? r.moveEyes != 0 : rng_.chance(p.moveEyes);
  l.start = ctx.time;
  l.end = ctx.time + len;
  l.nextTest = ctx.time + p.retest;
  if (l.object >= 0) {
    l.lastVelocity = *world_.object(static_cast<uint32_t>(l.object)).velocity.ptr();
    l.falsePosition = world_.object(static_cast<uint32_t>(l.object)).centre();
  }
  look_ = l;
  gaze_.lookLength.set(len);
  ++lookCount_;
  addAware(l.object);
  if (notifyRequester) notify(r, RequestStatus::Attended, EventReason::None, l.object);
  event(EventType::AttentionShift, EventReason::None, l.object, static_cast<double>(static_cast<int>(src)));
  return Outcome::Accepted;
}

bool AttentionManager::chooseMonitor(const Params& p, const FrameContext& ctx) {
  std::vector<size_t> tried;
  while (auto i = monitors_.mostOverdue(ctx.time, tried)) {
    const AttentionRequest r = monitors_.entries()[*i].request;
    if (process(r, LookSource::Monitor, p, ctx, true) == Outcome::Accepted) {
      if (monitors_.looked(*i, ctx.time)) notify(r, RequestStatus::Removed, EventReason::None, r.object);
      return true;
    }
    tried.push_back(*i);
  }
  return false;
}

bool AttentionManager::searchPeriphery(const Params& p, const FrameContext& ctx) {
  const glm::vec3 eye = gazeSrc_.eye();
  const glm::vec3 dir = gazeSrc_.gazeDir();
  std::vector<uint32_t> cand;
  world_.inCone(eye, dir, vision::kPeripheryHalfAngleDeg, static_cast<float>(p.radius),
                [&](const PhysicalObject& o) { cand.push_back(o.index()); });
  if (cand.empty()) return false;
  std::sort(cand.begin(), cand.end());
  const std::string feature(std::string_view(search_.feature.data(), strnlen(search_.feature.data(), search_.feature.size())));
  const size_t start = static_cast<size_t>(rng_.below(static_cast<int>(cand.size())));
  for (size_t k = 0; k < cand.size(); ++k) {
    const uint32_t i = cand[(start + k) % cand.size()];
    if (i == actor_.body().index()) continue;
    if (std::find(searched_.begin(), searched_.end(), static_cast<int32_t>(i)) != searched_.end()) continue;
    const PhysicalObject& o = world_.object(i);
    if (!vision::inPeripheralVision(eye, dir, world_.perceivedCentre(i))) continue;
    const auto v = actor_.seenFeature(o, feature);
    if (!v || !rng_.chance(*v)) continue;
    AttentionRequest r;
    r.kind = AttentionRequest::Immediate;
    r.target = AttentionRequest::Object;
    r.object = static_cast<int32_t>(i);
    r.requester = search_.requester;
    r.id = search_.requestId;
    if (process(r, LookSource::Search, p, ctx, false) == Outcome::Accepted) {
      searched_.push_back(static_cast<int32_t>(i));
      notify(r, RequestStatus::Found, EventReason::None, r.object);
      event(EventType::SearchFound, EventReason::None, r.object);
      return true;
    }
  }
  return false;
}

bool AttentionManager::stepSearch(const Params& p, const FrameContext& ctx, bool) {
  if (search_.phase == 0) {
    if (searchPeriphery(p, ctx)) return true;
    search_.phase = 1;
  }
  if (search_.phase == 1 || search_.phase == 2) {
    // A slow scan to the extreme left (+yaw) or right, stopping every few frames to search the
    // periphery again.
    Look l;
    l.active = 1;
    l.source = LookSource::Search;
    l.target = AttentionRequest::Local;
    l.scan = 1;
    l.moveEyes = 1;
    double yaw, pitch;
    anglesOf(gazeSrc_.gazeDir(), yaw, pitch);
    l.scanYaw = std::clamp(wrap180(yaw - actor_.yawDeg()), -kMaxHeadYaw, kMaxHeadYaw);
    l.scanTargetYaw = search_.phase == 1 ? kMaxHeadYaw : -kMaxHeadYaw;
    l.point = dirOf(l.scanTargetYaw, 0);
    l.start = ctx.time;
    l.end = ctx.time + kNeverEnds;
    l.nextSearchCheck = ctx.time + kSearchCheckInterval;
    l.requester = search_.requester;
    l.requestId = search_.requestId;
    look_ = l;
    gaze_.lookLength.set(std::abs(l.scanTargetYaw - l.scanYaw) / p.scanSpeed);
    ++lookCount_;
    event(EventType::AttentionShift, EventReason::None, -1, static_cast<double>(static_cast<int>(LookSource::Search)));
    return true;
  }
  // Both scans failed: a destination somewhere in the semicircle ahead, for the walking agents.
  const double a = rng_.uniform(-90.0, 90.0);
  const double dist = rng_.uniform(2.0, std::max(2.0, p.radius / 3.0));
  const glm::vec3 dest = *actor_.body().position.ptr() + rotateYaw(dirOf(a, 0), actor_.yawDeg()) * static_cast<float>(dist);
  searchDestination_.set(glm::vec3(dest.x, 0.0f, dest.z));
  ++search_.destinations;
  event(EventType::SearchDestination, EventReason::None, -1, a);
  search_.phase = 0;
  return false;
}

void AttentionManager::undirected(const Params& p, const FrameContext& ctx) {
  if (rng_.chance(p.lookForward)) {
    AttentionRequest r;
    r.target = AttentionRequest::Local;
    r.point = glm::normalize(p.defaultDir);
    if (process(r, LookSource::UndirectedForward, p, ctx, false) == Outcome::Accepted) return;
  }
  if (!rng_.chance(p.randomLocation)) {
    std::vector<int32_t> cand;
    for (int32_t i : aware_)
      if (static_cast<uint32_t>(i) != actor_.body().index()) cand.push_back(i);
    for (int failures = 0; !cand.empty() && failures < p.failures; ++failures) {
      const int32_t i = cand[static_cast<size_t>(rng_.below(static_cast<int>(cand.size())))];
      const double interest = actor_.seenFeature(world_.object(static_cast<uint32_t>(i)), "interest").value_or(0.0);
      if (!rng_.chance(interest)) continue;
      AttentionRequest r;
      r.target = AttentionRequest::Object;
      r.object = i;
      r.hasMinDistance = true;
      r.minDistance = 0;
      if (process(r, LookSource::UndirectedObject, p, ctx, false) == Outcome::Accepted) return;
    }
  }
  // A random location in the 180 degrees ahead, at the preferred gaze angle when it is kept.
  const double yaw = rng_.uniform(-90.0, 90.0);
  const double pitch = rng_.chance(p.maintainAngle) ? p.preferredAngle : rng_.uniform(-45.0, 30.0);
  AttentionRequest r;
  r.target = AttentionRequest::Location;
  r.point = gazeSrc_.eye() + rotateYaw(dirOf(yaw, pitch), actor_.yawDeg()) * static_cast<float>(kRandomLocationDistance);
  if (process(r, LookSource::UndirectedRandom, p, ctx, false) == Outcome::Accepted) return;
  // Only a head that must stay still can refuse all of these: look where the head points.
  AttentionRequest h;
  h.target = AttentionRequest::Local;
  h.point = dirOf(gazeCtl_.state().headYaw, gazeCtl_.state().headPitch);
  process(h, LookSource::UndirectedForward, p, ctx, false);
}

void AttentionManager::track(const Params& p, const FrameContext& ctx) {
  Look& l = look_;
  if (l.scan) {
    const double step = p.scanSpeed * ctx.dt;
    l.scanYaw = std::abs(l.scanTargetYaw - l.scanYaw) <= step ? l.scanTargetYaw
                                                              : l.scanYaw + (l.scanTargetYaw > l.scanYaw ? step : -step);
    if (ctx.time >= l.nextSearchCheck - 1e-9) {
      l.nextSearchCheck = ctx.time + kSearchCheckInterval;
      if (searchPeriphery(p, ctx)) return;  // found: the scan gives way to the object's look
    }
    if (l.scanYaw == l.scanTargetYaw) {
      l.active = 0;
      search_.phase = static_cast<uint8_t>(search_.phase + 1);
    }
    return;
  }
  if (l.target != AttentionRequest::Object || l.object < 0) return;
  const PhysicalObject& o = world_.object(static_cast<uint32_t>(l.object));
  const glm::vec3 vel = *o.velocity.ptr();
  const bool sharp = glm::length(vel - l.lastVelocity) > p.sharp;
  if (ctx.time >= l.nextTest - 1e-9 || sharp) {
    l.nextTest = ctx.time + p.retest;
    if (occluded(l.object, gazeSrc_.eye())) {
      ++l.failedTests;
      if (sharp && !l.falseObject) {
        // Changed course while hidden: follow a false object that keeps the old velocity.
        l.falseObject = 1;
        l.falseVelocity = l.lastVelocity;
      }
    } else {
      l.failedTests = 0;
      l.falseObject = 0;
    }
    if (l.failedTests >= 2) {
      l.active = 0;  // out of sight twice in a row: break the look off
      return;
    }
  }
  l.lastVelocity = vel;
  if (l.falseObject) l.falsePosition += l.falseVelocity * static_cast<float>(ctx.dt);
  else l.falsePosition = o.centre();
}

void AttentionManager::publish(const Params& p, const FrameContext& ctx) {
  const glm::vec3 eye = gazeSrc_.eye();
  glm::vec3 fix = *gaze_.fixation.ptr();
  if (look_.active && look_.moveEyes) fix = targetPoint(look_);
  double yaw, pitch;
  const glm::vec3 d = fix - eye;
  if (glm::length(d) > 1e-6f) {
    anglesOf(d, yaw, pitch);
    gazeCtl_.update(wrap180(yaw - actor_.yawDeg()), pitch, p.limits, ctx.dt);
  }
  const auto& s = gazeCtl_.state();
  gaze_.headYaw.set(s.headYaw);
  gaze_.headPitch.set(s.headPitch);
  gaze_.shoulderYaw.set(s.shoulderYaw);
  gaze_.fixation.set(fix);
  gaze_.eyesOnTarget.set(look_.active && look_.moveEyes);
  const int kind = !look_.active ? 0 : look_.scan ? 3 : static_cast<int>(look_.target);
  gaze_.focusKind.set(kind);
  gaze_.focusObject.set(look_.active ? look_.object : -1);
  gaze_.focusPoint.set(kind == 2 ? look_.point : kind == 3 ? (look_.scan ? dirOf(look_.scanYaw, 0) : look_.point) : glm::vec3(0.0f));
  gaze_.look.set(look_.active ? (look_.glance ? 1 : 2) : 0);
  gaze_.lookSource.set(look_.active ? static_cast<int>(look_.source) : 0);
  if (*gaze_.aware.ptr() != aware_) gaze_.aware.set(aware_);
  gaze_.lookCount.set(lookCount_);
  channel_.immediateLocked.set(look_.active && look_.immediate);
  searchActive_.set(search_.active != 0);
  searchDestinations_.set(search_.destinations);
  if (!notices_.empty()) channel_.status.set(notices_);
}

void AttentionManager::take(const AttentionRequest& r, double now) {
  switch (r.kind) {
    case AttentionRequest::Monitor: monitors_.add(r, now); break;
    case AttentionRequest::Purge:
      if (monitors_.purge(r.requester, r) > 0) notify(r, RequestStatus::Removed);
      break;
    case AttentionRequest::Search:
      search_ = SearchState{};
      search_.active = 1;
      search_.requester = r.requester;
      search_.requestId = r.id;
      search_.feature = r.feature;
      searched_.clear();
      break;
    case AttentionRequest::StopSearch:
      if (search_.active && search_.requester == r.requester) {
        search_.active = 0;
        if (look_.scan) look_.active = 0;
      }
      break;
    case AttentionRequest::Aware: addAware(r.object); break;
    default: break;
  }
}

void AttentionManager::advanceFrame(const FrameContext& ctx) {
  rng_ = random("attention");
  notices_.clear();
  forward_ = bodyForward(actor_);
  const Params p = params();
  const double now = ctx.time;
  // Objects that passed behind the actor leave the aware list; monitor requests whose target is
  // nearer than their minimum distance in front go.
  std::erase_if(aware_, [&](int32_t i) { return forwardDistance(world_.perceivedCentre(static_cast<uint32_t>(i))) < 0; });
  for (size_t i = monitors_.size(); i-- > 0;) {
    const AttentionRequest& r = monitors_.entries()[i].request;
    if (!r.hasMinDistance || r.target == AttentionRequest::Local) continue;
    const glm::vec3 t = r.target == AttentionRequest::Object ? world_.perceivedCentre(static_cast<uint32_t>(r.object)) : r.point;
    if (forwardDistance(t) < r.minDistance) {
      notify(r, RequestStatus::Removed, EventReason::TooNear, r.object);
      monitors_.remove(i);
    }
  }
  // The requests received since the last frame, in the order they were written.
  std::optional<AttentionRequest> immediate;
  const bool locked = look_.active && look_.immediate && now < look_.end - 1e-9;
  for (const AttentionRequest& r : pending_) {
    if (r.kind != AttentionRequest::Immediate) {
      take(r, now);
      continue;
    }
    if (locked || immediate) {
      notify(r, RequestStatus::Busy, EventReason::Busy, r.object);
      event(EventType::Busy, EventReason::Busy, r.target == AttentionRequest::Object ? r.object : -1);
    } else {
      immediate = r;
    }
  }
  pending_.clear();

  if (look_.active) track(p, ctx);
  bool started = false;
  if (immediate) started = process(*immediate, LookSource::Immediate, p, ctx, true) == Outcome::Accepted;
  if (!started && look_.active && look_.scan && !search_.active) look_.active = 0;
  if (!started && (!look_.active || now >= look_.end - 1e-9)) {
    look_.active = 0;
    // Figure 4.4: monitoring, then searching, then undirected attention.
    for (int k = 0; k < kMaxChoicesPerFrame && !look_.active; ++k) {
      if (chooseMonitor(p, ctx)) break;
      if (search_.active && stepSearch(p, ctx, false)) break;
      if (search_.active && search_.phase == 0 && k + 1 < kMaxChoicesPerFrame) continue;  // after a destination: search again
      undirected(p, ctx);
    }
  }
  publish(p, ctx);
}

void addAttentionAgents(Timeline& t, Actor& a, World& w, EventLog& log, const ActorDesc& d) {
  t.add<SceneRequests>(a, w, d.requests);
  t.add<PeripheralVision>(a, w, PeripheralVision::Config{});
  t.add<AttentionManager>(a, w, log);
}

}  // namespace gp
