#pragma once
// Retargeting captured motion onto the mannequin's proportions: scale by leg length, then IK to
// the end effectors. Only joint POSITIONS of the source (and, for head and hands, its rotations
// relative to their average) are used, so rigs whose zero-rotation poses differ (T-pose, arms
// down, lying along x, meaningless) retarget alike:
//  1. k = mannequin leg length / source leg length (thigh->shin->foot, averaged over the frames);
//     every source joint position is multiplied by k (about the source origin, on its floor).
//  2. Pelvis frame from the hip joints (sideways) and the hip-to-chest line (up); the pelvis is
//     placed so the mannequin's hip-joint midpoint sits on the source's. Chest frame from the
//     shoulders and the chest-to-head line; the spine takes the rotation halfway between.
//  3. Clavicles point along the source's clavicle-to-shoulder direction (at most 30 degrees off
//     rest). Arms and legs: two-bone IK to the scaled wrists/ankles, bending in the source's
//     elbow/knee plane. Feet aim at the source toe (or the foot's End Site), hinged like the knee.
//  4. Head and hands: the source's rotation expressed in the mannequin's chest / forearm frame,
//     with its mean over the clip removed (the clip's average is taken as neutral); the head turn
//     is shared 40/60 by neck and head and clamped to their limits.
// The root frame convention: the pelvis translation is relative to the root frame whose origin is
// the rest-pose hip position, i.e. the source floor (y = 0) is at y = -hipHeight.
#include <string>
#include <vector>

#include "mannequin/bvh.h"
#include "mannequin/rig_mapping.h"

namespace gp {

struct RetargetReport {
  float scale = 1.0f;             // k above
  float sourceLegLength = 0.0f;   // metres
  int unreachedTargets = 0;       // limb IK targets out of reach over all frames
};

// `source` must have the roles of a RigMapping (applyRigMapping) with hasRetargetRoles.
// Throws gp::Error naming the missing role otherwise.
MotionClip retargetToMannequin(const MotionClip& source, const Skeleton& mannequin, RetargetReport* report = nullptr);

// Rest-pose height of the mannequin's hips above its soles (metres).
float mannequinHipHeight(const Skeleton& mannequin);

// Loads a BVH file and retargets it: `rig` names a mapping (from `rigs`), or "" to detect one.
// A file whose skeleton is `mannequin` itself (the project's motions, exports) is not retargeted:
// its keys are used as they are, the pelvis moved into the root frame.
// Throws gp::Error when the file is bad or no mapping fits (naming the file and the rigs tried).
MotionClip importMotion(const std::string& bvhPath, const std::vector<RigMapping>& rigs, const std::string& rig = "",
                        const Skeleton& mannequin = Skeleton::mannequin(), const BvhOptions& options = {},
                        RetargetReport* report = nullptr);

}  // namespace gp
