#pragma once
// Projectile motion for the ball of thesis 3.5.2: gravity, and optionally drag proportional to
// the square of the speed, a = -rho |V| V. Positions in metres, y up; a launch's azimuth is
// measured like a yaw, from +z towards +x, and its elevation up from the horizontal.
#include <glm/glm.hpp>
#include <optional>

namespace gp::vision {

struct Launch {
  glm::vec3 from{0.0f};       // m, the ball's position at launch
  float speed = 20.0f;        // m/s, (0, 100], default 20
  float elevationDeg = 45.0f; // degrees up from the horizontal, [-90, 90], default 45
  float azimuthDeg = 0.0f;    // degrees from +z towards +x, default 0
  float drag = 0.0f;          // rho, 1/m, [0, 1], default 0 (no drag); a cricket ball is about 0.006
  float gravity = 9.81f;      // m/s^2, (0, 100], default 9.81
};

// Throws gp::Error naming the bad field ("launch: speed must be in (0, 100] m/s").
void validate(const Launch& launch);

glm::vec3 launchVelocity(const Launch& launch);  // m/s

// Without drag, the closed form: from + V t - g t^2 / 2 (the thesis's equations).
glm::vec3 dragFreePosition(const Launch& launch, float t);

struct BallState {
  glm::vec3 position{0.0f};  // m
  glm::vec3 velocity{0.0f};  // m/s
};

// Acceleration of the ball: (0, -g, 0) - rho |v| v, m/s^2.
glm::vec3 projectileAcceleration(glm::vec3 velocity, float drag, float gravity);

// One fourth-order Runge-Kutta step of dt seconds (exact without drag).
BallState stepProjectile(const BallState& s, float dt, float drag, float gravity);

// Where a ball would be after t seconds if its acceleration stayed `acceleration`:
// p + v t + a t^2 / 2. This is all the LOT fielder assumes about the ball.
glm::vec3 predictPosition(const BallState& s, glm::vec3 acceleration, float t);

// The first time after launch at which the ball comes down through height `y` (descending),
// found by integrating with steps of `dt` seconds and interpolating within the step. Empty if it
// never does within `maxTime` seconds (it never rose above y).
struct HeightCrossing {
  float time = 0.0f;         // s after launch
  glm::vec3 position{0.0f};  // m
};
std::optional<HeightCrossing> descendingCrossing(const Launch& launch, float y, float dt = 0.005f, float maxTime = 60.0f);

}  // namespace gp::vision
