#pragma once
// The project's own motions, authored procedurally (a documented tool rather than hand keying):
// walk, drink, catch and place, at 30 fps on the mannequin. Each pose is built from end-effector
// paths - planted feet, reaching hands, a gaze target - solved by the IK of ik.h, so the hands
// really reach where the objects are and planted feet do not slide. Every motion comes with a
// small JSON sidecar of contact facts for the competences that will use it (see docs/mannequin.md):
//   { "motion": "drink", "fps": 30, "frames": N, "hip_height": 0.97,
//     "contacts": [ { "effector": "left_hand", "time": 1.3, "frame": 39, "event": "grasp",
//                     "object": "can", "position": [x, y, z] } ... ],
//     "objects": { "can": { "radius": .., "height": .., "start": [..], "end": [..] } },
//     "steps": [ { "foot": "left", "plant": t, "lift": t, "position": [x, y, z] } ] }   (walk)
// Positions there are in the clip's BVH frame: metres, y up, the floor at y = 0, facing +z.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mannequin/motion_clip.h"

namespace gp {

struct AuthoredMotion {
  std::string name;       // "walk", "drink", "catch", "place"
  MotionClip clip;        // on Skeleton::mannequin(), keys every 1/30 s
  nlohmann::json sidecar; // the contact facts above
};

inline constexpr double kAuthoredFps = 30.0;

AuthoredMotion authorWalk();   // six steps of a straight walk along +z, 1.0 m/s, 120 steps/min
AuthoredMotion authorDrink();  // reach a can at the front left, drink, put it back
AuthoredMotion authorCatch();  // two-handed catch of a ball arriving in front of the chest
AuthoredMotion authorPlace();  // pick from a table on the right, put on a shelf on the left
std::vector<AuthoredMotion> authorAllMotions();

// Writes NAME.bvh and NAME.json for every authored motion into `dir` (created if needed).
// Returns the files written.
std::vector<std::string> writeAuthoredMotions(const std::string& dir);

}  // namespace gp
