#pragma once
// The clips actors play, loaded once per file and shared: a hundred actors playing one BVH file
// hold one MotionClip. Clips are imported onto the mannequin with importMotion (retargeted unless
// the file is on the mannequin already). The cache holds weak references keyed by the file's path,
// the rig asked for, its size and its modification time, so an edited file is read again and a clip
// no actor uses any more is freed.
#include <memory>
#include <string>

#include "mannequin/motion_clip.h"

namespace gp {

// Loads (or finds) the clip in `path` (a BVH file) on Skeleton::mannequin(); `rig` names the rig
// mapping (motions/rigs), "" detects it. Throws gp::Error naming the file and the reason.
// Thread-safe.
std::shared_ptr<const MotionClip> loadMotionShared(const std::string& path, const std::string& rig = "");

}  // namespace gp
