#include "mannequin/retarget.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"
#include "mannequin/ik.h"

namespace gp {

namespace {

glm::quat averageQuat(const std::vector<glm::quat>& qs) {
  if (qs.empty()) return glm::quat(1, 0, 0, 0);
  glm::vec4 acc(0.0f);
  const glm::quat ref = qs.front();
  for (glm::quat q : qs) {
    if (glm::dot(q, ref) < 0) q = -q;
    acc += glm::vec4(q.w, q.x, q.y, q.z);
  }
  const float l = glm::length(acc);
  if (l < 1e-9f) return glm::quat(1, 0, 0, 0);
  acc /= l;
  return glm::quat(acc.x, acc.y, acc.z, acc.w);
}

glm::quat limitAngle(const glm::quat& q, float maxDeg) {
  const float ang = 2.0f * std::acos(std::clamp(std::fabs(q.w), 0.0f, 1.0f));
  const float lim = glm::radians(maxDeg);
  if (ang <= lim || ang < 1e-6f) return q;
  return glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), q.w < 0 ? -q : q, lim / ang));
}

size_t req(const Skeleton& s, Role r) {
  const int j = s.joint(r);
  if (j < 0) throw Error(std::string("retarget: the source skeleton has no joint with the role '") + roleName(r) + "'");
  return static_cast<size_t>(j);
}

// True when `s` is `m` joint for joint: same count, parents, roles and offsets (within 0.1 mm).
bool sameMannequin(const Skeleton& s, const Skeleton& m) {
  if (s.size() != m.size()) return false;
  for (int i = 0; i < s.size(); ++i) {
    if (s[i].parent != m[i].parent || s[i].role != m[i].role) return false;
    if (i > 0 && glm::distance(s[i].offset, m[i].offset) > 1e-4f) return false;
  }
  return true;
}

}  // namespace

float mannequinHipHeight(const Skeleton& m) {
  const auto p = jointPositions(m, Pose::rest(m));
  const float leg = m.legLength();
  const int foot = m.joint(Role::LeftFoot), pelvis = m.joint(Role::Pelvis);
  if (foot < 0 || pelvis < 0 || leg <= 0) return 0.0f;
  return p[static_cast<size_t>(pelvis)].y - (p[static_cast<size_t>(foot)].y - 0.07f * leg / 0.86f);
}

MotionClip retargetToMannequin(const MotionClip& src, const Skeleton& m, RetargetReport* report) {
  const Skeleton& s = src.skeleton();
  if (src.empty()) throw Error("retarget: the source clip has no keys");
  // Source joints by role.
  const size_t sPel = req(s, Role::Pelvis), sChest = req(s, Role::Chest), sHead = req(s, Role::Head);
  const Role limbRoles[4][3] = {{Role::LeftUpperArm, Role::LeftForearm, Role::LeftHand},
                                {Role::RightUpperArm, Role::RightForearm, Role::RightHand},
                                {Role::LeftThigh, Role::LeftShin, Role::LeftFoot},
                                {Role::RightThigh, Role::RightShin, Role::RightFoot}};
  size_t sLimb[4][3];
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 3; ++k) sLimb[l][k] = req(s, limbRoles[l][k]);
  (void)sPel;
  const int sClav[2] = {s.joint(Role::LeftClavicle), s.joint(Role::RightClavicle)};
  const int sToe[2] = {s.joint(Role::LeftToe), s.joint(Role::RightToe)};
  for (Role r : {Role::Pelvis, Role::Spine, Role::Chest, Role::Neck, Role::Head, Role::LeftClavicle, Role::RightClavicle, Role::LeftToe, Role::RightToe})
    if (m.joint(r) < 0) throw Error(std::string("retarget: the target skeleton has no '") + roleName(r) + "' joint");
  const TwoBoneChain chains[4] = {limbChain(m, Limb::LeftArm), limbChain(m, Limb::RightArm), limbChain(m, Limb::LeftLeg), limbChain(m, Limb::RightLeg)};
  const size_t mPel = static_cast<size_t>(m.joint(Role::Pelvis)), mSpine = static_cast<size_t>(m.joint(Role::Spine)),
               mChest = static_cast<size_t>(m.joint(Role::Chest)), mNeck = static_cast<size_t>(m.joint(Role::Neck)),
               mHead = static_cast<size_t>(m.joint(Role::Head));
  const size_t mClav[2] = {static_cast<size_t>(m.joint(Role::LeftClavicle)), static_cast<size_t>(m.joint(Role::RightClavicle))};
  const size_t mToe[2] = {static_cast<size_t>(m.joint(Role::LeftToe)), static_cast<size_t>(m.joint(Role::RightToe))};

  // Source world transforms of every key.
  const int nk = src.keyCount();
  std::vector<std::vector<RigidTransform>> sw(static_cast<size_t>(nk));
  double legSum = 0;
  for (int k = 0; k < nk; ++k) {
    forwardKinematics(s, src.keyPose(k), sw[static_cast<size_t>(k)]);
    const auto& w = sw[static_cast<size_t>(k)];
    for (int l = 2; l < 4; ++l)
      legSum += 0.5 * (glm::distance(w[sLimb[l][0]].translation, w[sLimb[l][1]].translation) +
                       glm::distance(w[sLimb[l][1]].translation, w[sLimb[l][2]].translation));
  }
  const float srcLeg = static_cast<float>(legSum / nk);  // per frame: the mean of the two legs
  const float mLeg = m.legLength();
  if (!(srcLeg > 1e-4f) || !(mLeg > 0)) throw Error("retarget: the source legs have no length");
  const float k = mLeg / srcLeg;
  const float hipHeight = mannequinHipHeight(m);
  const Pose rest = Pose::rest(m);
  const glm::vec3 thighMid = 0.5f * (m[chains[2].upper].offset + m[chains[3].upper].offset);

  std::vector<Pose> poses(static_cast<size_t>(nk), rest);
  std::vector<glm::quat> headRel(static_cast<size_t>(nk)), handRel[2];
  handRel[0].resize(static_cast<size_t>(nk));
  handRel[1].resize(static_cast<size_t>(nk));
  int unreached = 0;
  std::vector<RigidTransform> w;
  for (int f = 0; f < nk; ++f) {
    const auto& S = sw[static_cast<size_t>(f)];
    auto P = [&](size_t j) { return S[j].translation * k; };
    Pose& pose = poses[static_cast<size_t>(f)];
    const glm::vec3 lHip = P(sLimb[2][0]), rHip = P(sLimb[3][0]);
    const glm::vec3 hipMid = 0.5f * (lHip + rHip);
    const glm::quat Rp = basisFromAxes(P(sChest) - hipMid, lHip - rHip, 1, 0);
    const glm::quat Rc = basisFromAxes(P(sHead) - P(sChest), P(sLimb[0][0]) - P(sLimb[1][0]), 1, 0);
    const glm::quat Rs = glm::normalize(glm::slerp(Rp, glm::dot(Rp, Rc) < 0 ? -Rc : Rc, 0.5f));
    const glm::vec3 pelvisPos = hipMid - Rp * thighMid;
    pose.translation[mPel] = pelvisPos - glm::vec3(0, hipHeight, 0);
    pose.rotation[mPel] = Rp;
    pose.rotation[mSpine] = glm::normalize(glm::conjugate(Rp) * Rs);
    pose.rotation[mChest] = glm::normalize(glm::conjugate(Rs) * Rc);
    forwardKinematics(m, pose, w);
    // Clavicles.
    for (int side = 0; side < 2; ++side) {
      if (sClav[side] < 0) continue;
      const glm::vec3 dir = P(sLimb[side][0]) - P(static_cast<size_t>(sClav[side]));
      if (glm::length(dir) < 0.01f) continue;
      const glm::vec3 restDir = m[chains[side].upper].offset;
      const glm::quat Wc = alignFrames(restDir, glm::vec3(0, 1, 0), dir, Rc * glm::vec3(0, 1, 0));
      pose.rotation[mClav[side]] = limitAngle(glm::normalize(glm::conjugate(Rc) * Wc), 30.0f);
    }
    forwardKinematics(m, pose, w);
    // Limbs.
    for (int l = 0; l < 4; ++l) {
      const glm::vec3 A = w[static_cast<size_t>(chains[l].upper)].translation;
      const glm::vec3 pole = A + (P(sLimb[l][1]) - P(sLimb[l][0]));
      // w is in root space (floor at -hipHeight): the scaled source target is moved into it.
      const IkResult r = solveTwoBone(m, chains[l], pose, w, P(sLimb[l][2]) - glm::vec3(0, hipHeight, 0), pole);
      if (!r.reached) ++unreached;
    }
    // Feet aim at the toes.
    for (int side = 0; side < 2; ++side) {
      const size_t sf = sLimb[2 + side][2];
      glm::vec3 toe;
      if (sToe[side] >= 0) toe = P(static_cast<size_t>(sToe[side]));
      else if (s[static_cast<int>(sf)].hasEndSite) toe = S[sf].apply(s[static_cast<int>(sf)].endSite) * k;
      else continue;
      const glm::vec3 dir = toe - P(sf);
      if (glm::length(dir) < 0.01f) continue;
      const size_t mf = static_cast<size_t>(chains[2 + side].end), ms = static_cast<size_t>(chains[2 + side].mid);
      const glm::vec3 hinge = w[ms].rotation * glm::vec3(1, 0, 0);
      const glm::quat Wf = alignFrames(m[static_cast<int>(mToe[side])].offset, glm::vec3(1, 0, 0), dir, hinge);
      pose.rotation[mf] = glm::normalize(glm::conjugate(w[ms].rotation) * Wf);
    }
    // Head and hands: source rotation in the mannequin's frames (neutralised after the loop).
    headRel[static_cast<size_t>(f)] = glm::normalize(glm::conjugate(Rc) * S[sHead].rotation);
    for (int side = 0; side < 2; ++side)
      handRel[side][static_cast<size_t>(f)] = glm::normalize(glm::conjugate(w[static_cast<size_t>(chains[side].mid)].rotation) * S[sLimb[side][2]].rotation);
  }
  const glm::quat kHead = glm::conjugate(averageQuat(headRel));
  const glm::quat kHand[2] = {glm::conjugate(averageQuat(handRel[0])), glm::conjugate(averageQuat(handRel[1]))};
  MotionClip out(m);
  for (int f = 0; f < nk; ++f) {
    Pose& pose = poses[static_cast<size_t>(f)];
    // Remove the mean so the average source pose maps to the mannequin's neutral one; conjugating
    // by the mean keeps the rotation's axis in the mannequin's frame.
    const glm::quat T = glm::normalize(headRel[static_cast<size_t>(f)] * kHead);
    const glm::quat neck = glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), T.w < 0 ? -T : T, 0.4f));
    pose.rotation[mNeck] = neck;
    pose.rotation[mHead] = glm::normalize(glm::conjugate(neck) * T);
    clampNeckAndHead(m, pose);
    for (int side = 0; side < 2; ++side)
      pose.rotation[static_cast<size_t>(chains[side].end)] = limitAngle(glm::normalize(handRel[side][static_cast<size_t>(f)] * kHand[side]), 80.0f);
    if (!pose.finite()) throw Error("retarget: frame " + std::to_string(f) + " gave a non-finite pose");
    out.addKey(src.keyTime(f), std::move(pose));
  }
  if (report) {
    report->scale = k;
    report->sourceLegLength = srcLeg;
    report->unreachedTargets = unreached;
  }
  return out;
}

MotionClip importMotion(const std::string& path, const std::vector<RigMapping>& rigs, const std::string& rig, const Skeleton& mannequin,
                        const BvhOptions& options, RetargetReport* report) {
  const BvhClip b = loadBvh(path, options);
  const RigMapping* m = rig.empty() ? detectRig(b.skeleton(), rigs) : findRig(rigs, rig);
  if (!m) {
    std::string names;
    for (const auto& r : rigs) names += (names.empty() ? "" : ", ") + r.name;
    throw Error(path + ": " + (rig.empty() ? "no rig mapping matches its joint names" : "no rig mapping named '" + rig + "'") + " (mappings: " + names + ")");
  }
  if (!hasRetargetRoles(*m)) throw Error(path + ": rig mapping '" + m->name + "' lacks roles that retargeting needs");
  Skeleton mapped;
  try {
    mapped = applyRigMapping(b.skeleton(), *m);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  if (sameMannequin(mapped, mannequin)) {
    // The file is already on this mannequin (one of the project's own motions, or an export):
    // retargeting would only lose detail (it removes the clip's mean head and hand rotation), so
    // the keys are taken as they are, the pelvis moved from the file's floor frame to the root frame.
    const glm::vec3 hip(0, mannequinHipHeight(mannequin), 0);
    MotionClip out(mannequin);
    for (int k = 0; k < b.clip.keyCount(); ++k) {
      Pose p = b.clip.keyPose(k);
      p.translation[0] -= hip;
      for (int j = 1; j < p.size(); ++j) p.translation[static_cast<size_t>(j)] = mannequin[j].offset;
      out.addKey(b.clip.keyTime(k), std::move(p));
    }
    if (report) *report = RetargetReport{1.0f, mannequin.legLength(), 0};
    return out;
  }
  MotionClip src(mapped);
  for (int k = 0; k < b.clip.keyCount(); ++k) src.addKey(b.clip.keyTime(k), b.clip.keyPose(k));
  return retargetToMannequin(src, mannequin, report);
}

}  // namespace gp
