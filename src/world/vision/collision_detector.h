#pragma once
// Collision detection by a constant gaze-movement angle (thesis 3.5.1, after Cutting, Vishton and
// Braren): the bearing of the fixated object relative to the actor's heading is taken when the
// fixation starts and when it ends; if the two are roughly the same (and the object is getting
// closer) a collision is coming. A bearing that moves towards (or across) the heading means the
// object will pass in front; one that moves away means it will pass behind.
//
// A large object (a wall, a car seen side-on) can hit the actor with a part other than its centre,
// so it gets one of two tests instead (selectable):
//  - extreme points: the bearing changes at the object's two extreme points (its leftmost and
//    rightmost corners as seen at the fixation's start) have opposite signs, so some point between
//    them keeps a constant bearing;
//  - Peper, Bootsma, Mestre and Bakker: the rate of change of the object's visual direction
//    divided by the rate of change of the angle it subtends lies within (-1/2, 1/2).
// All angles are horizontal (in the ground plane), in degrees; positive bearings are towards +x
// when the heading is +z. The inputs are plain states so the World and the walking agents can call
// this with whatever they track.
#include <optional>

#include "world/vision/oriented_box.h"
#include "world/vision/time_to_contact.h"

namespace gp::vision {

// The actor at one instant.
struct ViewerState {
  glm::vec3 eye{0.0f};         // m
  float headingYawDeg = 0.0f;  // direction of travel, degrees from +z towards +x
  glm::vec3 velocity{0.0f};    // m/s
};

// A point-like object at one instant.
struct PointState {
  glm::vec3 position{0.0f};  // m
  glm::vec3 velocity{0.0f};  // m/s
};

enum class LargeObjectTest { ExtremePoints, PeperRatio };

struct CollisionParams {
  // "Roughly the same": a bearing change over the fixation at or below this is a collision
  // course. Degrees, [0, 45], default 1.
  float sameAngleDeg = 1.0f;
  // An object whose extreme points subtend more than this at the fixation's start gets the
  // large-object test. Degrees, [0, 180], default 5 (180 disables it).
  float largeObjectAngleDeg = 5.0f;
  LargeObjectTest largeTest = LargeObjectTest::ExtremePoints;
  // Peper et al.'s bound on |d direction / d subtended angle|. [0, 10], default 0.5.
  float peperLimit = 0.5f;
};

enum class CollisionVerdict {
  Collision,       // on a collision course and getting closer
  PassInFront,     // the object will cross the actor's path ahead of it
  PassBehind,      // the object will cross behind the actor (or keeps drifting away from its path)
  NotApproaching,  // receding, or no relative motion along the line of sight (TTC negative or none)
  InContact,       // the object is at the eye (horizontally) or the eye is inside its footprint
};
const char* toString(CollisionVerdict v);  // "collision", "pass_in_front", "pass_behind", "not_approaching", "in_contact"

struct CollisionJudgement {
  CollisionVerdict verdict = CollisionVerdict::NotApproaching;
  bool collision() const { return verdict == CollisionVerdict::Collision || verdict == CollisionVerdict::InContact; }
  // Bearing of the point (or the box's centre) relative to the heading, degrees (-180, 180].
  float bearingStartDeg = 0.0f, bearingEndDeg = 0.0f, bearingChangeDeg = 0.0f;
  bool largeObject = false;  // the large-object test decided
  float subtendedStartDeg = 0.0f, subtendedEndDeg = 0.0f;  // angle between the extreme points, degrees
  float extremeChangeDeg[2] = {0.0f, 0.0f};  // bearing change at the lower- and higher-bearing extreme point
  std::optional<float> peperRatio;            // large + Peper: empty when the subtended angle did not grow
  TimeToContact ttc;                          // horizontal, at the end of the fixation
};

// Bearing of `target` seen from `eye`, relative to the heading, degrees (-180, 180]; 0 when the
// two are horizontally at the same place. Throws gp::Error for NaN or infinite input.
float bearingDeg(glm::vec3 eye, float headingYawDeg, glm::vec3 target);

// A point-like object observed at the start and at the end of a fixation. Throws gp::Error for
// NaN or infinite input, or a parameter out of range.
CollisionJudgement judgeCollision(const ViewerState& start, const ViewerState& end, const PointState& objectStart,
                                  const PointState& objectEnd, const CollisionParams& params = {});

// A box (translating with `boxVelocity`, m/s, at the end) observed at the start and the end of a
// fixation. The TTC is to the nearest point of the box's footprint. Throws gp::Error as above and
// for an invalid box.
CollisionJudgement judgeCollision(const ViewerState& start, const ViewerState& end, const OrientedBox& boxStart,
                                  const OrientedBox& boxEnd, glm::vec3 boxVelocity, const CollisionParams& params = {});

}  // namespace gp::vision
