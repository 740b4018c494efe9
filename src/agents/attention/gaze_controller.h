#pragma once
// The gaze controller (thesis 4.4.4, "Moving the eyes and head"): turns a gaze direction (yaw and
// pitch of the line from the eyes to the fixation point, relative to the body's heading) into
// head and shoulder angles, as the attention manager publishes them.
//  - The eyes alone cover a target within the head thresholds (separate yaw and pitch) of the
//    current head direction; saccades are instantaneous, so the eyes are always on target.
//  - Beyond them the head turns to face the target at the head rotation speed (deg/s), and keeps
//    following it while it moves (the head is "already moving").
//  - A target within the thresholds of the centre (straight ahead) brings the head back there.
//  - The shoulders turn half as far as the head once the head is beyond the shoulder threshold
//    (yaw), at half the head's speed; otherwise they go back to straight.
//  - Keep head still / keep shoulders still freeze them where they are.
#include <array>
#include <cstdint>

namespace gp {

struct GazeLimits {
  double headSpeed = 150;        // deg/s, > 0
  double headThresholdYaw = 15;  // deg
  double headThresholdPitch = 10;
  double shoulderThresholdYaw = 45;  // deg
  bool keepHeadStill = false;
  bool keepShouldersStill = false;
};

constexpr double kMaxHeadYaw = 90;    // deg, |head yaw| relative to the body
constexpr double kMaxHeadPitch = 60;  // deg
constexpr double kMaxShoulderYaw = 45;

class GazeController {
 public:
  struct State {
    double headYaw = 0, headPitch = 0, shoulderYaw = 0;  // deg, relative to the body
    uint8_t headMoving = 0;  // the head is turning towards the target (keeps following it)
    std::array<uint8_t, 7> pad_{};  // no implicit padding: snapshots are bit-exact
    bool operator==(const State&) const = default;
  };

  // True when the eyes alone can reach (yaw, pitch) from the current head direction.
  bool withinEyes(double yaw, double pitch, const GazeLimits& l) const;
  // One frame towards gaze direction (yaw, pitch) (deg, body-relative). `speedOverride` > 0
  // replaces the head speed (the slow scans of a search).
  void update(double yaw, double pitch, const GazeLimits& l, double dt, double speedOverride = 0);
  State& state() { return s_; }
  const State& state() const { return s_; }

 private:
  State s_;
};

}  // namespace gp
