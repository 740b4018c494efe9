#pragma once
// Reading SteerSuite test cases (issue 11): the benchmark's scenario XML, as described in
// shared/steersuite/README.md, into plain data. Regions are kept as written here; expanding them
// is steersuite_random.h's job, converting to a scene steersuite_scene.h's.
//
// The XML reader is our own small one: it skips comments and processing instructions wherever they
// are (two public files put the <?xml?> declaration after a comment), ignores namespaces (it
// compares local names only) and trims text. Element strictness follows SteerSuite's reader:
// unknown children are errors everywhere except inside initialConditions and inside a goal.
// Units are the file's: metres, seconds, m/s, degrees; the ground is x-z, +y up.
#include <glm/glm.hpp>
#include <string>
#include <utility>
#include <vector>

namespace gp::steersuite {

// A small XML element tree: local names, trimmed text, attributes as written, 1-based lines.
struct XmlElement {
  std::string name;                                         // local name (any prefix removed)
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;                                         // character data directly inside, trimmed
  std::vector<XmlElement> children;
  int line = 0;
};
// Parses XML text. Throws gp::Error("FILE:LINE: reason") for malformed input.
XmlElement parseXml(const std::string& text, const std::string& fileNameForMessages);

struct Bounds {
  float xmin = 0, xmax = 0, ymin = 0, ymax = 0, zmin = 0, zmax = 0;
};

struct Goal {
  enum Type { SeekStaticTarget, FleeStaticTarget, SeekDynamicTarget, FleeDynamicTarget, FlowStaticDirection,
              FlowDynamicDirection, Idle, GroupTarget, SeekAxisAlignedBoxRegion };
  Type type = SeekStaticTarget;
  glm::vec3 targetLocation{0.0f};   // m
  glm::vec3 targetDirection{0.0f};
  std::string targetName;           // dynamic targets: another agent's name
  std::string flowType;             // flowDynamicDirection's `type`
  bool hasGoalRegion = false;
  Bounds goalRegion;                // seekAxisAlignedBoxRegion: arrival anywhere inside
  bool hasDesiredSpeed = false;
  float desiredSpeed = 0;           // m/s; the file must give it for a goal to be run
  float timeDuration = 100000;      // s, default 100000; no engine acts on it
  bool targetIsRandom = false;      // one flag for `random`, random targetLocation, random targetDirection
  std::string steeringAlgorithm;    // optional Behaviour block (v1.2)
  std::vector<std::pair<std::string, std::string>> parameters;  // Behaviour parameters, key -> value
  int line = 0;
};
const char* goalTypeName(Goal::Type t);

struct InitialConditions {
  bool hasRadius = false, hasSpeed = false, hasDirection = false, hasPosition = false;
  float radius = 0;                 // m
  float speed = 0;                  // m/s
  glm::vec3 position{0.0f};
  bool positionRandom = false;
  glm::vec3 direction{0.0f};
  bool directionRandom = false;
  bool hasColor = false, colorRandom = false;
  glm::vec3 color{0.0f};
};

// An <agent>, <agentRegion> or <agentEmitter> as written.
struct AgentSpec {
  enum Kind { Agent, Region, Emitter };
  Kind kind = Agent;
  std::string name;
  InitialConditions init;
  std::vector<Goal> goals;
  int numAgents = 1;                // Region
  Bounds regionBounds;              // Region
  int line = 0;
};

// An obstacle element as written.
struct ObstacleSpec {
  enum Kind { Box, Circle, OrientedBox, OrientedWall, Polygon, Region };
  Kind kind = Box;
  Bounds bounds;                    // Box
  glm::vec3 position{0.0f};         // Circle, OrientedBox, OrientedWall
  bool positionRandom = false;      // such an obstacle is dropped by expansion, as SteerSuite does
  float radius = 0, height = 0;     // Circle
  glm::vec3 size{0.0f};             // OrientedBox/OrientedWall
  float thetaY = 0;                 // deg
  double doorLocation = 0, doorRadius = 0;
  bool doorRandom = false;
  std::vector<glm::vec3> vertices;  // Polygon
  int numObstacles = 0;             // Region
  Bounds regionBounds;              // Region
  float obstacleSize = 0;           // m, Region: edge length of each square box
  float obstacleHeight = 0;         // m, Region
  int line = 0;
};

struct CameraView {
  glm::vec3 position{0.0f, 30.0f, -0.5f};  // defaults when a field is missing, as SteerSuite's
  glm::vec3 lookat{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovy = 45;                           // deg
};

struct TestCase {
  std::string file;                 // for messages
  std::string version;              // 1.0, 1.1 or 1.2
  std::string name, description, passingCriteria;
  Bounds worldBounds;               // unreliable (inverted in writer-generated files); never validated against
  std::vector<CameraView> cameras;  // SteerSim applies only the first
  std::vector<AgentSpec> agents;    // <agent> and <agentRegion> in file order
  std::vector<AgentSpec> emitters;  // <agentEmitter> in file order
  std::vector<ObstacleSpec> obstacles;  // every obstacle element in file order
};

// Reads a test case. Throws gp::Error("FILE:LINE: reason") for bad XML or bad content.
TestCase readTestCase(const std::string& path);
TestCase parseTestCase(const std::string& text, const std::string& fileNameForMessages);

}  // namespace gp::steersuite
