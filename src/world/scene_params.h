#pragma once
// The canonical lists of an actor's parameters that a scene file may set: the attention manager's
// (thesis 4.4.5, plus the values issue 5 says the thesis leaves open) and the walking agents'
// (thesis chapter 6). The scene loader validates `attention` and `walking` blocks against these
// tables; the simulation creates one comm per entry (bundle path actors.<id>.attention.<name> or
// actors.<id>.walking.<name>) with the default when the scene gives no value.
//
// The thesis names these parameters but gives no numbers for most of them. Where it gives one
// (the 20-50% / 40% maximum step height, the 15 cm and 50 cm clearances, the 80% and 35% crossing
// points, the 15 failures of undirected looking) the table uses it; every other default is this
// project's choice, picked to give plausible behaviour, and is marked "(project default)" in
// docs/scene-format.md.
#include <array>
#include <span>
#include <string_view>

namespace gp {

enum class ParamKind {
  Number,     // a real number in [min, max]
  Integer,    // a whole number in [min, max]
  Flag,       // true or false; default is def != 0
  Direction,  // an array of 3 numbers, not all zero, each in [min, max]; default is defDir
};

struct ParamSpec {
  const char* name;
  ParamKind kind;
  const char* unit;   // "" for flags; "1" for probabilities and ratios
  double min;
  double max;
  double def;
  std::array<double, 3> defDir;  // Direction only
  const char* doc;
};

// Attention manager (4.4.5). Angles are degrees, head-relative: yaw about +y, pitch positive up.
inline constexpr ParamSpec kAttentionParams[] = {
    {"look_forward", ParamKind::Number, "1", 0, 1, 0.5, {}, "probability that undirected attention looks forward rather than around"},
    {"preferred_gaze_angle", ParamKind::Number, "deg", -90, 90, -10, {}, "preferred angle of gaze to the horizontal, positive up"},
    {"maintain_gaze_angle", ParamKind::Number, "1", 0, 1, 0.5, {}, "probability that a new look keeps the preferred gaze angle when the target allows"},
    {"glance_at_centre", ParamKind::Number, "1", 0, 1, 0.5, {}, "probability that a look in the forward direction is a glance rather than a gaze"},
    {"glance_at_surroundings", ParamKind::Number, "1", 0, 1, 0.5, {}, "probability that a look at the surroundings is a glance rather than a gaze"},
    {"glance_length_mean", ParamKind::Number, "s", 0.04, 60, 0.5, {}, "mean length of a glance"},
    {"glance_length_sd", ParamKind::Number, "s", 0, 60, 0.2, {}, "standard deviation of the length of a glance"},
    {"gaze_length_mean", ParamKind::Number, "s", 0.04, 60, 2.0, {}, "mean length of a gaze"},
    {"gaze_length_sd", ParamKind::Number, "s", 0, 60, 0.8, {}, "standard deviation of the length of a gaze"},
    {"head_rotation_speed", ParamKind::Number, "deg/s", 1, 1000, 150, {}, "angular speed of the head turning towards a target"},
    {"head_threshold_yaw", ParamKind::Number, "deg", 0, 90, 15, {}, "horizontal angle beyond which the head turns rather than only the eyes"},
    {"head_threshold_pitch", ParamKind::Number, "deg", 0, 90, 10, {}, "vertical angle beyond which the head turns rather than only the eyes"},
    {"shoulder_threshold_yaw", ParamKind::Number, "deg", 0, 180, 45, {}, "horizontal angle beyond which the shoulders turn (half as far as the head)"},
    {"shoulder_threshold_pitch", ParamKind::Number, "deg", 0, 90, 30, {}, "vertical angle beyond which the shoulders turn"},
    {"keep_head_still", ParamKind::Flag, "", 0, 1, 0, {}, "the head may not turn: only the eyes move; targets out of their range are rejected"},
    {"keep_shoulders_still", ParamKind::Flag, "", 0, 1, 0, {}, "the shoulders may not turn"},
    {"move_eyes_probability", ParamKind::Number, "1", 0, 1, 1.0, {}, "probability of moving the eyes with an attention shift when a request does not say; 4.4.4: normally 1, since a shift the viewer cannot see is of little use"},
    {"default_direction", ParamKind::Direction, "1", -1, 1, 0, {0, 0, 1}, "the forward direction of undirected attention, relative to the body (+z forward)"},
    {"perception_radius", ParamKind::Number, "m", 0.1, 1000, 30, {}, "objects farther than this are not seen by peripheral vision"},
    {"immediate_ttc", ParamKind::Number, "s", 0, 60, 1.5, {}, "peripheral capture with 0 < TTC below this makes an immediate request"},
    {"peripheral_monitor_probability", ParamKind::Number, "1", 0, 1, 0.3, {}, "probability that a peripheral capture above immediate_ttc makes a monitor request"},
    {"occlusion_retest_interval", ParamKind::Number, "s", 0.01, 10, 0.5, {}, "how often a tracked object's visibility is re-tested"},
    {"sharp_velocity_change", ParamKind::Number, "m/s", 0, 100, 1.0, {}, "change of a tracked object's velocity that counts as sharp and triggers a re-test"},
    {"search_scan_speed", ParamKind::Number, "deg/s", 1, 1000, 60, {}, "speed of the slow left and right scans of a search"},
    {"random_location_probability", ParamKind::Number, "1", 0, 1, 0.1, {}, "probability that a look-around goes to a random location rather than an object"},
    {"look_around_failures", ParamKind::Integer, "1", 1, 1000, 15, {}, "rejected object choices after which a look-around goes to a random location"},
};

// Walking agents (chapter 6). Ratios are to the actor's leg length unless said otherwise.
inline constexpr ParamSpec kWalkingParams[] = {
    {"speed_modifier", ParamKind::Number, "1", 0.25, 4, 1.0, {}, "time scale of the walk: 2 takes each step in half the time"},
    {"max_step_height", ParamKind::Number, "1", 0.2, 0.5, 0.4, {}, "highest obstacle stepped over, as a fraction of leg length (6.4.1)"},
    {"max_step_width", ParamKind::Number, "1", 0, 2, 0.5, {}, "widest (deepest along the path) obstacle stepped over, as a fraction of leg length"},
    {"step_over_tendency", ParamKind::Number, "1", 0, 1, 0.9, {}, "the actor's tendency to step over; times the object's step_over feature gives the probability"},
    {"right_bias", ParamKind::Number, "1", 0, 1, 0.6, {}, "probability of passing on the right when both sides are equally short"},
    {"safe_ttc", ParamKind::Number, "s", 0, 60, 3.0, {}, "side-on collision with TTC above this: speed up and pass in front"},
    {"stop_ttc", ParamKind::Number, "s", 0, 60, 1.5, {}, "side-on collision with TTC below this: stop (at most safe_ttc)"},
    {"imminent_ttc", ParamKind::Number, "s", 0, 60, 1.0, {}, "an object in the path with TTC below this goes straight to the walking agents (6.3.1)"},
    {"speed_up_modifier", ParamKind::Number, "1", 1, 4, 1.4, {}, "speed modifier used to pass in front"},
    {"speed_up_extent", ParamKind::Number, "1", 1, 2, 1.2, {}, "transform extent (step length) used to pass in front"},
    {"lead_clearance", ParamKind::Number, "m", 0, 1, 0.15, {}, "height of the lead foot above an obstacle it steps over"},
    {"trail_clearance", ParamKind::Number, "m", 0, 1, 0.5, {}, "height of the trail foot above an obstacle it steps over"},
    {"lead_cross_fraction", ParamKind::Number, "1", 0.05, 0.95, 0.8, {}, "point of its stride at which the lead foot crosses the obstacle"},
    {"trail_cross_fraction", ParamKind::Number, "1", 0.05, 0.95, 0.35, {}, "point of its stride at which the trail foot crosses the obstacle"},
    {"walk_around_clearance", ParamKind::Number, "m", 0, 10, 0.5, {}, "gap left between the body and an obstacle's edge when walking around it"},
    {"collision_angle_tolerance", ParamKind::Number, "deg", 0, 45, 2.0, {}, "change of bearing still counted as 'roughly the same' by the collision detector (3.5.1)"},
    {"ground_height_threshold", ParamKind::Number, "1", 0, 0.5, 0.03, {}, "Ground: feet closer in height than this fraction of leg length are 'not clearly' apart"},
    {"ground_speed_threshold", ParamKind::Number, "1/s", 0, 10, 0.1, {}, "Ground: feet slower than this (leg lengths per second) count as not moving"},
    {"footfall_tolerance", ParamKind::Number, "m", 0.001, 0.5, 0.01, {}, "curve following: Newton steps stop when the step length is within this"},
    {"arrive_radius", ParamKind::Number, "m", 0.05, 10, 0.3, {}, "a destination counts as reached within this distance"},
    {"max_speed", ParamKind::Number, "m/s", 0, 20, 0, {}, "highest walking or running speed; 0 for no limit"},
    {"attention_gating", ParamKind::Flag, "", 0, 1, 1, {}, "only attended objects are tested for collisions; false tests every object every frame"},
    {"planner", ParamKind::Flag, "", 0, 1, 0, {}, "use the global path planner (Recast/Detour) for intermediate destinations"},
    {"crowd_steering", ParamKind::Flag, "", 0, 1, 0, {}, "in a crowd (three or more bodies within 1.5 m), steer by every aware body's motion at once rather than one obstacle at a time"},
    {"body_radius", ParamKind::Number, "m", 0.05, 2, 0.2, {}, "radius of the actor's body for its own collision avoidance (path corridor, miss distances, detours)"},
};

inline constexpr std::span<const ParamSpec> attentionParams() { return kAttentionParams; }
inline constexpr std::span<const ParamSpec> walkingParams() { return kWalkingParams; }

// The entry called `name`, or nullptr.
inline const ParamSpec* findParam(std::span<const ParamSpec> table, std::string_view name) {
  for (const auto& p : table)
    if (name == p.name) return &p;
  return nullptr;
}

}  // namespace gp
