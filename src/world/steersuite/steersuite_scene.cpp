#include "world/steersuite/steersuite_scene.h"

#include <algorithm>
#include <cmath>

#include "comms/error.h"

namespace gp::steersuite {

double headingToYaw(float hx, float hz) {
  if (hx == 0 && hz == 0) return 0;
  return std::atan2(static_cast<double>(hx), static_cast<double>(hz)) * 180.0 / M_PI;
}

namespace {

bool hasLocation(const Goal& g) {
  return g.type == Goal::SeekStaticTarget || g.type == Goal::FleeStaticTarget || g.type == Goal::SeekAxisAlignedBoxRegion;
}

ObjectDesc obstacleObject(const Obstacle& o, size_t index, const ConvertOptions& opt) {
  ObjectDesc d;
  d.id = "obstacle" + std::to_string(index);
  d.flags = {"avoid", "occluding"};
  d.colour = {0.55f, 0.5f, 0.45f};
  const float minSide = 0.01f;  // m; a zero-width box is still a wall in SteerSuite
  const float tall = static_cast<float>(opt.minObstacleHeight);
  switch (o.kind) {
    case ObstacleSpec::Circle:
      d.shape.kind = ShapeDesc::Cylinder;
      d.shape.radius = o.radius;
      d.shape.height = std::max(o.height, tall);
      d.position = {o.position.x, 0.0f, o.position.z};
      break;
    case ObstacleSpec::OrientedBox:
    case ObstacleSpec::OrientedWall:
      d.shape.kind = ShapeDesc::Box;
      d.shape.box = {std::max(o.size.x, minSide), std::max(o.size.y, tall), std::max(o.size.z, minSide)};
      d.position = {o.position.x, 0.0f, o.position.z};
      // SteerSuite's rotation (x' = x cos + z sin) turns +z towards +x for positive thetaY, as our yaw does.
      d.yaw = std::fmod(static_cast<double>(o.thetaY), 360.0);
      break;
    default: {  // Box, and a Polygon as its bounding box
      const Bounds& b = o.bounds;
      d.shape.kind = ShapeDesc::Box;
      d.shape.box = {std::max(b.xmax - b.xmin, minSide), std::max(b.ymax - b.ymin, tall), std::max(b.zmax - b.zmin, minSide)};
      d.position = {0.5f * (b.xmin + b.xmax), 0.0f, 0.5f * (b.zmin + b.zmax)};
    }
  }
  return d;
}

}  // namespace

ConvertedCase convertToScene(const ExpandedCase& input, const ConvertOptions& opt) {
  ExpandedCase c = input;
  resolveRandomGoals(c);
  ConvertedCase out;
  SceneDescription& s = out.scene;
  s.description = "SteerSuite test case '" + c.source.name + "' (" + c.source.file + ")";
  s.fps = opt.fps;
  s.seed = opt.seed;

  double longest = 0;  // s, the longest straight-line time along an agent's goals at its desired speeds
  auto addActor = [&](const Agent& a, const std::string& id, bool metric) {
    ActorDesc d;
    d.id = id;
    d.position = {a.position.x, 0.0f, a.position.z};
    d.yaw = headingToYaw(a.direction.x, a.direction.z);
    SteerActorInfo info;
    info.id = id;
    info.radius = a.radius;
    info.initialSpeed = a.speed;
    info.goals = a.goals;
    info.inMetricSet = metric;
    float maxSpeed = 0;
    double t = 0;
    glm::vec3 from = d.position;
    for (const Goal& g : a.goals) {
      info.desiredSpeeds.push_back(g.desiredSpeed);
      maxSpeed = std::max(maxSpeed, g.desiredSpeed);
      if (!hasLocation(g)) continue;
      const glm::vec3 to{g.targetLocation.x, 0.0f, g.targetLocation.z};
      d.destinations.push_back(to);
      if (g.desiredSpeed > 0) t += glm::length(to - from) / g.desiredSpeed;
      from = to;
    }
    longest = std::max(longest, t);
    // walking.max_speed's range is [0, 20] m/s; no public file comes near the top.
    d.walking["max_speed"] = std::min(20.0, static_cast<double>(maxSpeed));
    s.actors.push_back(std::move(d));
    out.actors.push_back(std::move(info));
  };
  for (size_t i = 0; i < c.agents.size(); ++i) addActor(c.agents[i], "agent" + std::to_string(i), true);
  for (size_t i = 0; i < c.emitters.size(); ++i) addActor(c.emitters[i], "emitter" + std::to_string(i), true);

  for (size_t i = 0; i < c.obstacles.size(); ++i) s.objects.push_back(obstacleObject(c.obstacles[i], i, opt));

  for (size_t i = 0; i < c.source.cameras.size(); ++i) {
    const CameraView& v = c.source.cameras[i];
    CameraDesc cam;
    cam.name = i == 0 ? "suggested" : "suggested" + std::to_string(i + 1);
    cam.position = v.position;
    cam.target = v.lookat;
    cam.fov_deg = v.fovy;
    if (cam.position == cam.target || !(cam.fov_deg > 0 && cam.fov_deg <= 170)) continue;  // unusable view
    s.cameras.push_back(cam);
  }

  out.timeLimit = std::max(opt.minLength, opt.timeLimitFactor * longest);
  s.frames = static_cast<int>(std::min<double>(std::ceil(out.timeLimit * opt.fps), SceneLimits::maxFrames));
  out.timeLimit = s.frames / s.fps;
  // Validate through the scene loader, so whatever reads the result sees a checked scene.
  out.scene = parseScene(sceneToJson(s), c.source.file + " (converted)");
  return out;
}

}  // namespace gp::steersuite
