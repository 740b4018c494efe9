#pragma once
// Exporting a simulated scene's final animation (what `geppetto export` writes):
//  * BVH: one actor's mannequin, one frame per scene frame at the scene's frame rate, in world
//    coordinates (metres, y up, the floor at y = 0): the exported root carries the actor's global
//    root transform, so the file plays the actor where it was in the scene.
//  * glTF 2.0 (.gltf with the buffer embedded, or .glb): the whole scene. Each mannequin is a node
//    hierarchy - the actor's root node (its global root transform) and one node per joint - with
//    its body as rigid parts, one mesh per joint (the parts that follow it, eyes with their sclera
//    and iris); every object is a node with its mesh. One animation, sampled at every scene frame
//    (LINEAR), animates what moves: joint rotations, pelvis translations, actor roots and objects.
//    Node names: the actor or object id for its node, "ACTOR:JOINT" for a joint (joint names of
//    Skeleton::mannequin, e.g. "anna:left_hand").
#include <string>
#include <vector>

#include "agents/scene/simulation.h"
#include "mannequin/skeleton.h"

namespace tinygltf {
class Model;
}

namespace gp {

// The actor's mannequin pose at each frame in [first, last], world coordinates: the pelvis
// translation and rotation include the global root transform. Throws gp::Error for an unknown
// actor or an actor without a mannequin agent.
std::vector<Pose> actorWorldPoses(Simulation& sim, const std::string& actorId, int first, int last);

// BVH text of the actor's animation over frames [first, last] (frame time 1/fps).
std::string actorBvh(Simulation& sim, const std::string& actorId, int first, int last);
void saveActorBvh(Simulation& sim, const std::string& actorId, const std::string& path, int first, int last);

struct GltfExportOptions {
  int first = 0, last = -1;  // scene frames exported (last -1: the scene's last frame)
  int segments = 12;         // sides of each body capsule (8..64)
};
// The glTF model of the scene; time 0 of the animation is frame `first`.
tinygltf::Model sceneGltf(Simulation& sim, const GltfExportOptions& o = {});
// Writes `path`: binary glTF when it ends in .glb, else JSON glTF with the buffer embedded.
// Throws gp::Error naming the file when it cannot be written.
void saveSceneGltf(Simulation& sim, const std::string& path, const GltfExportOptions& o = {});

}  // namespace gp
