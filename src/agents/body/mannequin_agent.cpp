#include "agents/body/mannequin_agent.h"

#include <algorithm>
#include <cmath>

#include "agents/body/motion_library.h"
#include "agents/timeline.h"
#include "comms/comm_bundle.h"
#include "comms/error.h"
#include "mannequin/eyes.h"
#include "mannequin/ik.h"
#include "mannequin/retarget.h"

namespace gp {

namespace {

constexpr float kBlendIn = 0.25f;  // s, fade-in of a clip that starts after time 0

size_t at(const Skeleton& s, Role r) { return static_cast<size_t>(s.joint(r)); }

// The lowest of the sole's heel, ball and tip points (world).
glm::vec3 solePoint(const Skeleton& s, const std::vector<RigidTransform>& w, Role foot, Role toe, float k) {
  const RigidTransform& f = w[at(s, foot)];
  const RigidTransform& t = w[at(s, toe)];
  const MannequinDims d = MannequinDims::forHeight(1.75f * k);
  const glm::vec3 pts[3] = {f.apply(glm::vec3(0, -d.ankleHeight, -0.05f * k)), t.apply(glm::vec3(0, -d.toeHeight, 0)),
                            t.apply(glm::vec3(0, -d.toeHeight, 0.06f * k))};
  glm::vec3 low = pts[0];
  for (const glm::vec3& p : pts)
    if (p.y < low.y) low = p;
  return low;
}

template <class T>
const Comm<T>* findComm(const CommBundle* b, const char* name) {
  if (!b) return nullptr;
  CommBase* c = b->find(name);
  return c && c->type() == typeid(T) ? static_cast<const Comm<T>*>(c) : nullptr;
}

}  // namespace

BodyLandmarks BodyLandmarks::forHeight(float height) {
  BodyLandmarks l;
  const float k = height / 1.75f;
  l.leftPalm *= k;
  l.rightPalm *= k;
  return l;
}

BodyReport measureBody(const Skeleton& s, const Pose& pose, const RigidTransform& root) {
  std::vector<RigidTransform> w;
  return measureBody(s, pose, root, s.legLength() / 0.86f, w);
}

BodyReport measureBody(const Skeleton& s, const Pose& pose, const RigidTransform& root, float k, std::vector<RigidTransform>& w) {
  forwardKinematics(s, pose, w, root);
  const BodyLandmarks lm = BodyLandmarks::forHeight(1.75f * k);
  BodyReport r;
  const RigidTransform& le = w[at(s, Role::LeftEye)];
  const RigidTransform& re = w[at(s, Role::RightEye)];
  r.eyes = 0.5f * (le.translation + re.translation);
  r.head = r.eyes;
  r.pelvis = w[at(s, Role::Pelvis)].translation;
  r.leftHand = w[at(s, Role::LeftHand)].apply(lm.leftPalm);
  r.rightHand = w[at(s, Role::RightHand)].apply(lm.rightPalm);
  r.leftFoot = solePoint(s, w, Role::LeftFoot, Role::LeftToe, k);
  r.rightFoot = solePoint(s, w, Role::RightFoot, Role::RightToe, k);
  r.headOrientation = glm::normalize(w[at(s, Role::Head)].rotation);
  r.leftHandOrientation = glm::normalize(w[at(s, Role::LeftHand)].rotation);
  r.rightHandOrientation = glm::normalize(w[at(s, Role::RightHand)].rotation);
  const glm::vec3 g = le.rotation * glm::vec3(0, 0, 1) + re.rotation * glm::vec3(0, 0, 1);
  const float gl = glm::length(g);
  r.gazeDir = gl > 1e-6f ? g / gl : r.headOrientation * glm::vec3(0, 0, 1);
  return r;
}

bool applyGaze(const Skeleton& s, Pose& pose, const RigidTransform& root, const GazeGoal& g) {
  auto fin = [](double v, double lim) { return std::isfinite(v) ? std::clamp(v, -lim, lim) : 0.0; };
  const double shoulder = fin(g.shoulderYaw, 45.0);
  const double yaw = fin(g.headYaw, 90.0) - shoulder;  // what the neck and head turn beyond the torso
  const double pitch = -fin(g.headPitch, 60.0);        // the joints' pitch is positive down
  if (shoulder != 0) {
    // The torso turns under the arms: the hands keep where the clip put them (a reach still reaches
    // the can), the elbows bending in the plane through their old positions.
    thread_local std::vector<RigidTransform> before, w;  // scratch: every turned actor, every frame
    forwardKinematics(s, pose, before);
    twistTorso(s, pose, static_cast<float>(shoulder));
    forwardKinematics(s, pose, w);
    for (Limb limb : {Limb::LeftArm, Limb::RightArm}) {
      const TwoBoneChain c = limbChain(s, limb);
      const auto e = static_cast<size_t>(c.end), m = static_cast<size_t>(c.mid);
      solveTwoBone(s, c, pose, w, before[e].translation, before[m].translation, before[e].rotation);
    }
  }
  // The neck takes 40 % and the head 60 %; what the head cannot take beyond its limit goes to the
  // neck, so together they reach the sum of their limits.
  auto split = [](double total, double headLim) {
    double head = 0.6 * total;
    if (std::fabs(head) > headLim) head = std::copysign(headLim, head);
    return std::pair<float, float>(static_cast<float>(total - head), static_cast<float>(head));
  };
  const JointLimit hl = headLimit();
  const auto [ny, hy] = split(yaw, hl.yawDeg);
  const auto [np, hp] = split(pitch, pitch > 0 ? hl.pitchDownDeg : hl.pitchUpDeg);
  const size_t n = at(s, Role::Neck), h = at(s, Role::Head);
  pose.rotation[n] = glm::normalize(pose.rotation[n] * fromYawPitchRoll(ny, np, 0));
  pose.rotation[h] = glm::normalize(pose.rotation[h] * fromYawPitchRoll(hy, hp, 0));
  clampNeckAndHead(s, pose);
  if (!g.eyesOnTarget) {
    pose.rotation[at(s, Role::LeftEye)] = glm::quat(1, 0, 0, 0);
    pose.rotation[at(s, Role::RightEye)] = glm::quat(1, 0, 0, 0);
    return false;
  }
  const EyeAim a = aimEyes(s, pose, g.fixation, FixationSpace::World, root);
  return a.clamped[0] || a.clamped[1];
}

MannequinAgent::MannequinAgent(Actor& actor, const SceneDescription& scene, const ActorDesc& desc)
    : Agent("mannequin." + actor.id()), actor_(actor), hipHeight_(mannequinHipHeight(skeleton_)), scale_(skeleton_.legLength() / 0.86f), rest_(Pose::rest(skeleton_)) {
  // Standing underneath every clip, so a clip that starts later fades in from it.
  auto standing = std::make_shared<MotionClip>(skeleton_);
  standing->addKey(0.0f, rest_);
  player_.play(ClipPlay{standing, 0.0f, std::numeric_limits<float>::infinity(), Playback::Once, 0.0f, 0.0f});
  for (size_t i = 0; i < desc.play.size(); ++i) {
    const PlayDesc& p = desc.play[i];
    const std::string where = "actor '" + actor.id() + "': play[" + std::to_string(i) + "]";
    std::shared_ptr<const MotionClip> clip;
    try {
      clip = loadMotionShared(resolveAssetPath(scene, p.motion), p.rig);
    } catch (const Error& e) {
      throw Error(where + ".motion: " + e.what());
    }
    if (!(p.time >= 0) || !std::isfinite(p.time)) throw Error(where + ".time: must be a time >= 0 s");
    ClipPlay cp;
    cp.clip = std::move(clip);
    cp.start = static_cast<float>(p.time);
    cp.mode = p.loop ? Playback::Loop : Playback::Once;
    cp.blendIn = p.time > 0 ? kBlendIn : 0.0f;
    player_.play(std::move(cp));
  }
  CommBundle& b = actor.bundle().child("body");
  auto v3 = [&](const char* name, const char* doc) { return &b.addContinuous<glm::vec3>(name, glm::vec3(0.0f), {doc}); };
  auto q4 = [&](const char* name, const char* doc) { return &b.addContinuous<glm::quat>(name, glm::quat(1, 0, 0, 0), {doc}); };
  eyes_ = v3("eyes", "the point between the eyes, world [m]");
  head_ = v3("head", "the head effector: the point between the eyes, world [m]");
  leftHand_ = v3("left_hand", "centre of the left palm, world [m]");
  rightHand_ = v3("right_hand", "centre of the right palm, world [m]");
  leftFoot_ = v3("left_foot", "lowest point of the left sole, world [m]");
  rightFoot_ = v3("right_foot", "lowest point of the right sole, world [m]");
  pelvis_ = v3("pelvis", "the pelvis joint, world [m]");
  headOri_ = q4("head_orientation", "the head joint's rotation, world");
  leftHandOri_ = q4("left_hand_orientation", "the left hand joint's rotation, world");
  rightHandOri_ = q4("right_hand_orientation", "the right hand joint's rotation, world");
  gazeDir_ = v3("gaze_dir", "unit direction the eyes look, world");
  eyesClamped_ = &b.addContinuous<bool>("eyes_clamped", false, {"an eye stopped at its limit this frame"});
  pose_ = &b.addContinuous<BodyPose>("pose", BodyPose{}, {"the whole pose: root transform, pelvis, joint rotations"});
  // Values before frame 0: the pose at time 0 where the body stands at frame 0, without gaze.
  RigidTransform root = rootTransform();
  if (auto p = actor.body().position.keyedAt(0)) root.translation = *p + glm::vec3(0, hipHeight_, 0);
  if (auto q = actor.body().orientation.keyedAt(0)) root.rotation = glm::normalize(*q);
  basePose(0.0, work_);
  publish(measureBody(skeleton_, work_, root), false, BodyPose::fromPose(work_, root), true);
  bindGaze();
}

void MannequinAgent::bindGaze() {
  const CommBundle* g = actor_.bundle().findChild("gaze");
  headYaw_ = findComm<double>(g, "head_yaw");
  headPitch_ = findComm<double>(g, "head_pitch");
  shoulderYaw_ = findComm<double>(g, "shoulder_yaw");
  eyesOnTarget_ = findComm<bool>(g, "eyes_on_target");
  fixation_ = findComm<glm::vec3>(g, "fixation");
  const CommBundle* m = actor_.bundle().findChild("motion");
  for (size_t i = 0; i < kPoseLayerNames.size(); ++i) layers_[i] = findComm<PoseLayer>(m, kPoseLayerNames[i]);
}

void MannequinAgent::reset() { bindGaze(); }

RigidTransform MannequinAgent::rootTransform() const {
  const glm::quat q = *actor_.body().orientation.ptr();
  const float l = glm::length(q);
  return RigidTransform{l > 1e-6f ? q / l : glm::quat(1, 0, 0, 0), *actor_.body().position.ptr() + glm::vec3(0, hipHeight_, 0)};
}

void MannequinAgent::basePose(double t, Pose& out) const {
  if (!player_.sample(static_cast<float>(t), out) || !out.finite()) out = rest_;
}

void MannequinAgent::advanceFrame(const FrameContext& ctx) {
  basePose(ctx.time, work_);
  RigidTransform root = rootTransform();
  for (const Comm<PoseLayer>* l : layers_)
    if (l && l->hasValue()) blendPoseLayer(skeleton_, *l->ptr(), work_, root);
  bool clamped = false;
  const bool haveGaze = headYaw_ && headYaw_->hasValue();
  if (haveGaze) {
    GazeGoal g;
    g.headYaw = *headYaw_->ptr();
    if (headPitch_ && headPitch_->hasValue()) g.headPitch = *headPitch_->ptr();
    if (shoulderYaw_ && shoulderYaw_->hasValue()) g.shoulderYaw = *shoulderYaw_->ptr();
    g.eyesOnTarget = eyesOnTarget_ && eyesOnTarget_->hasValue() && *eyesOnTarget_->ptr() && fixation_ && fixation_->hasValue();
    if (g.eyesOnTarget) g.fixation = *fixation_->ptr();
    clamped = applyGaze(skeleton_, work_, root, g);
  }
  if (!work_.finite()) work_ = rest_;
  publish(measureBody(skeleton_, work_, root, scale_, joints_), clamped, BodyPose::fromPose(work_, root), false);
}

void MannequinAgent::publish(const BodyReport& r, bool clamped, const BodyPose& bp, bool initial) {
  auto put = [initial](auto* c, const auto& v) {
    if (initial) c->setInitial(v);
    else c->set(v);
  };
  put(eyes_, r.eyes);
  put(head_, r.head);
  put(leftHand_, r.leftHand);
  put(rightHand_, r.rightHand);
  put(leftFoot_, r.leftFoot);
  put(rightFoot_, r.rightFoot);
  put(pelvis_, r.pelvis);
  put(headOri_, r.headOrientation);
  put(leftHandOri_, r.leftHandOrientation);
  put(rightHandOri_, r.rightHandOrientation);
  put(gazeDir_, r.gazeDir);
  put(eyesClamped_, clamped);
  put(pose_, bp);
}

MannequinAgent& addMannequinAgent(Timeline& timeline, Actor& actor, const SceneDescription& scene, const ActorDesc& desc) {
  return timeline.add<MannequinAgent>(actor, scene, desc);
}

}  // namespace gp
