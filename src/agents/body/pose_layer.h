#pragma once
// PoseLayer: a whole-body pose another agent asks the mannequin to show over its clips - the walk
// generator's step, a competence's adapted motion. Producers own a continuous comm
// `actors.<id>.motion.<name>` (names `walk`, then `action`, applied in that order) and write it every
// frame they run; MannequinAgent blends each layer in by its weight before the gaze goes on top.
// A producer that moves the actor also keeps the body object's position and orientation in step
// with pose.root, because vision, collisions and other actors see the body object, not the pose.
#include <array>
#include <type_traits>

#include "mannequin/body_pose.h"

namespace gp {

struct PoseLayer {
  BodyPose pose;      // pose.root: the global root transform the layer wants (world)
  float weight = 0;   // in [0, 1]: 0 leaves what is below, 1 replaces it
};
static_assert(std::is_trivially_copyable_v<PoseLayer>, "PoseLayer lives in a continuous comm");

// The layer names MannequinAgent reads, in the order it applies them.
inline constexpr std::array<const char*, 2> kPoseLayerNames = {"walk", "action"};

// Blends `layer` into (pose, root) by its weight: joint rotations and the root rotation slerped,
// the pelvis and root position lerped. A weight outside [0, 1] is clamped; a non-finite layer is
// ignored (nothing non-finite reaches the body comms).
void blendPoseLayer(const Skeleton& mannequin, const PoseLayer& layer, Pose& pose, RigidTransform& root);

}  // namespace gp
