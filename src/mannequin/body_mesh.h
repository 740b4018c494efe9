#pragma once
// The mannequin's body: capsules per bone built with OpenMesh, and eyes with a light sclera and a
// dark iris as separate parts so gaze reads in close-ups (thesis Figure 4.12). Plain data for a
// renderer: each part is a triangle mesh in the frame of the joint it follows.
//   world vertex = rootTransform * jointWorld(pose) * position        (rigid parts), or
//   world vertex = rootTransform * jointWorld(pose) * inverse(bind) * (bind * position)  (skinning)
#include <string>
#include <vector>

#include "mannequin/skeleton.h"

namespace gp {

struct BodyPart {
  std::string name;                  // e.g. "left_forearm", "left_eye_iris"
  std::vector<glm::vec3> positions;  // metres, in the joint's frame
  std::vector<glm::vec3> normals;    // unit, per vertex, in the joint's frame
  std::vector<uint32_t> indices;     // triangles, counter-clockwise seen from outside
  glm::vec3 colour{1.0f};            // linear RGB, 0..1
  int joint = -1;                    // the joint the part follows
  glm::mat4 bind{1.0f};              // the joint's rest transform in the actor's root frame
};

struct BodyColours {
  glm::vec3 skin{0.86f, 0.68f, 0.56f};
  glm::vec3 shirt{0.25f, 0.42f, 0.66f};
  glm::vec3 trousers{0.22f, 0.22f, 0.28f};
  glm::vec3 shoes{0.12f, 0.10f, 0.09f};
  glm::vec3 sclera{0.95f, 0.95f, 0.92f};
  glm::vec3 iris{0.18f, 0.11f, 0.05f};
};

// Builds the parts for a skeleton made by Skeleton::mannequin (any height). `segments` (8..64,
// default 16) is the number of sides of each capsule.
std::vector<BodyPart> buildBodyMesh(const Skeleton& mannequin, const BodyColours& colours = {}, int segments = 16);

}  // namespace gp
