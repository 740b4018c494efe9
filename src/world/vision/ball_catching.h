#pragma once
// Running to catch a long ball (thesis 3.5.2), for a point fielder: the fielder is a point on the
// ground with an eye `eyeHeight` above it, and the strategies turn what the eye sees of the ball
// into a velocity (LOT) or an acceleration (Chapman/Tresilian). The two controllers are usable on
// their own, one call per frame, by an agent that moves a mannequin; simulateCatch() runs one
// with a projectile ball and reports the outcome.
//
// Angles: psi is the ball's elevation above the horizontal seen from the eye; alpha its
// horizontal direction against a reference direction fixed when the strategy starts (the
// horizontal direction from the eye to the ball at that moment; the thesis leaves it arbitrary).
// Both strategies start when the ball is first seen above eye height; before that the fielder
// stands still.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "world/vision/projectile.h"

namespace gp::vision {

// What the fielder perceives of the ball at one instant.
struct BallObservation {
  glm::vec3 position{0.0f};      // m
  glm::vec3 velocity{0.0f};      // m/s
  glm::vec3 acceleration{0.0f};  // m/s^2
};

// The optical quantities of the ball seen from an eye moving with `eyeVelocity`.
struct OpticalState {
  float tanPsi = 0.0f, dTanPsi = 0.0f;      // tan(elevation) and its rate, 1/s
  float alphaDeg = 0.0f, dAlphaDeg = 0.0f;  // horizontal direction from world +x (degrees) and its rate, deg/s
  float horizontalDistance = 0.0f;          // m
};
OpticalState opticalState(const BallObservation& ball, glm::vec3 eye, glm::vec3 eyeVelocity);

// ---- Linear Optical Trajectory (McBeath, Shaffer and Kaiser) ----
struct LotParams {
  // t: how far ahead the desired position is computed and reached. Seconds, [0.05, 5], default 0.5.
  float lookahead = 0.5f;
};

// When the ball rises above eye height the rates V_psi = d tan psi/dt and V_alpha = d tan alpha/dt
// are taken as the values to keep. Each frame the desired tangents t ahead are
// tan psi_d = tan psi + V_psi t and tan alpha_d = tan alpha + V_alpha t; the ball's position t
// ahead is predicted from its current velocity and acceleration, and the fielder's desired
// position then is z_fd = z_b - (y_b - h) / (tan psi_d sqrt(tan^2 alpha_d + 1)),
// x_fd = x_b - tan alpha_d (z_b - z_fd) (in the reference frame: z along the reference
// direction). The velocity that gets there in t is the output. When the predicted ball would be
// below eye height at t (the last moments of the flight), the look-ahead shrinks to the predicted
// time of its eye-height crossing, where the formula puts the fielder under the ball (and the
// velocity is the displacement over at least 0.02 s, so the last step has no spike).
class LotFielder {
 public:
  explicit LotFielder(float eyeHeight = 1.6f, LotParams params = {});
  // Desired ground velocity (m/s, y = 0) for this instant; zero until the ball is above eye height.
  glm::vec3 desiredVelocity(const BallObservation& ball, glm::vec3 fielderPosition, glm::vec3 fielderVelocity);
  bool engaged() const { return engaged_; }
  float vPsi() const { return vPsi_; }      // 1/s
  float vAlpha() const { return vAlpha_; }  // 1/s
  glm::vec3 referenceDirection() const { return glm::vec3(ref_.x, 0.0f, ref_.y); }

 private:
  float h_;
  LotParams p_;
  bool engaged_ = false;
  float vPsi_ = 0.0f, vAlpha_ = 0.0f;
  glm::vec2 ref_{0.0f, 1.0f}, side_{1.0f, 0.0f};  // reference z and x axes, world (x, z)
};

// ---- Chapman / Dienes-McLeod with Tresilian's second acceleration ----
struct ChapmanParams {
  // k: a1 = -k (d tan psi/dt - V_psi0) along the horizontal direction to the ball. m/s, [0, 1000],
  // default 200. (The thesis writes a1 = -d tan psi/dt, k = 1 in its unstated units; with k = 1
  // in metres and seconds the fielder barely moves.)
  float psiGain = 200.0f;
  // c: a2 = (1/c) d alpha/dt, with d alpha/dt in degrees per second, across the direction to the
  // ball. deg s / m, [1, 10000], default 100 (the thesis: "values around 100 seemed to work best").
  float c = 100.0f;
};

class ChapmanFielder {
 public:
  explicit ChapmanFielder(float eyeHeight = 1.6f, ChapmanParams params = {});
  // Ground acceleration (m/s^2, y = 0) for this instant: a1 along the direction to the ball plus
  // a2 across it, so at the angle beta = arctan(a2 / a1) to it; zero until the ball is above eye height.
  glm::vec3 acceleration(const BallObservation& ball, glm::vec3 fielderPosition, glm::vec3 fielderVelocity);
  bool engaged() const { return engaged_; }
  float targetRate() const { return vPsi0_; }  // V_psi0, 1/s

 private:
  float h_;
  ChapmanParams p_;
  bool engaged_ = false;
  float vPsi0_ = 0.0f;
};

// ---- Simulation ----
enum class CatchStrategy { LinearOpticalTrajectory, ChapmanTresilian };
const char* toString(CatchStrategy s);  // "lot", "chapman"

struct CatchParams {
  CatchStrategy strategy = CatchStrategy::LinearOpticalTrajectory;
  float eyeHeight = 1.6f;         // m, (0, 3], default 1.6
  float catchRadius = 0.5f;       // m: caught when the eye is this close to the ball as it falls through eye height; (0, 5], default 0.5
  std::optional<float> maxSpeed;  // m/s, > 0: the fastest the fielder can run; default none
  float dt = 0.01f;               // s, simulation step, (0, 0.1], default 0.01
  float maxTime = 60.0f;          // s, give up after this long, default 60
  LotParams lot;
  ChapmanParams chapman;
};

struct CatchSample {
  float time = 0.0f;              // s since launch
  glm::vec3 ball{0.0f};           // m
  glm::vec3 fielder{0.0f};        // m, the fielder's ground point
  glm::vec3 fielderVelocity{0.0f};// m/s
};

enum class CatchOutcome {
  Caught,         // the eye was within catchRadius of the ball as it came down through eye height
  Missed,         // it was not
  NeverAboveEye,  // the ball never rose above eye height, so neither strategy started
};
const char* toString(CatchOutcome o);  // "caught", "missed", "never_above_eye"

struct CatchResult {
  CatchOutcome outcome = CatchOutcome::Missed;
  bool caught() const { return outcome == CatchOutcome::Caught; }
  float engageTime = 0.0f;            // s: when the ball rose above eye height
  float crossingTime = 0.0f;          // s: when it came down through eye height (or the end of the run)
  glm::vec3 ballAtCrossing{0.0f};     // m
  glm::vec3 eyeAtCrossing{0.0f};      // m
  float closestApproach = 0.0f;       // m: eye-to-ball distance as the ball falls through eye height
  float minDistance = 0.0f;           // m: least eye-to-ball distance while the strategy ran
  float requiredSpeed = 0.0f;         // m/s: straight-line distance from the start to the crossing point / time available
  float peakSpeed = 0.0f;             // m/s: fastest the fielder ran
  float timeAtSpeedLimit = 0.0f;      // s spent held to maxSpeed
  bool speedLimited() const { return timeAtSpeedLimit > 0.0f; }
  float pathLength = 0.0f;            // m run
  float turnBack = 0.0f;              // m: see turnBackDistance()
  std::vector<CatchSample> path;      // one sample per step, from launch to the crossing
  std::string summary() const;        // one line: outcome, distances, speeds
};

// Throws gp::Error on bad launch, fielder position or parameters.
CatchResult simulateCatch(const Launch& launch, glm::vec3 fielderStart, const CatchParams& params);

// How far the fielder ran towards the ball before turning back: along the horizontal direction
// from its start towards the ball at launch, the largest min(advance, retreat) over any peak of
// its progress (the advance from the lowest progress before the peak, the retreat to the lowest
// after it). 0 for a fielder whose progress never reverses. m.
float turnBackDistance(const std::vector<CatchSample>& path, glm::vec3 towards);

// ---- Random launches, from numbers the caller draws ----
struct CatchScenario {
  Launch launch;
  glm::vec3 fielderStart{0.0f};  // m, ground point
  glm::vec3 landing{0.0f};       // m, where the ball comes down through eye height
};
struct ScenarioRanges {
  float minSpeed = 15.0f, maxSpeed = 30.0f;               // m/s
  float minElevationDeg = 30.0f, maxElevationDeg = 70.0f; // degrees
  float launchHeight = 1.0f;                               // m, below eye height so the strategy starts mid-flight
  float maxLandingDistance = 25.0f;                        // m, fielder start to landing point
  float minLaunchDistance = 5.0f;                          // m, fielder start to launch point
};
// A launch from the origin and a fielder within maxLandingDistance of where it comes down, from
// five uniform numbers in [0, 1) (speed, elevation, azimuth, offset radius, offset direction).
// A fielder that would stand within minLaunchDistance of the launch is mirrored through the
// landing point instead.
CatchScenario catchScenario(const std::array<double, 5>& u, float drag, float eyeHeight, const ScenarioRanges& ranges = {});

}  // namespace gp::vision
