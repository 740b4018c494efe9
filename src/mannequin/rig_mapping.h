#pragma once
// RigMapping: which joint of a captured rig plays which mannequin role. One small JSON file per rig
// (motions/rigs/NAME.json):
//   { "name": "cmu-motionbuilder",
//     "description": "...",
//     "roles": { "pelvis": "Hips", "left_thigh": "LeftUpLeg", ... },   // role -> joint name
//     "signature": ["LowerBack", "Neck1"] }                           // optional extra joints
// Roles are the snake_case names of gp::Role. A rig is detected when every joint it names (roles
// and signature) exists in the skeleton; among those the one naming the most joints wins. To add a
// rig, drop another file in the folder.
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "mannequin/skeleton.h"

namespace gp {

struct RigMapping {
  std::string name;
  std::string description;
  std::array<std::string, kRoleCount> joints;  // per Role: the rig's joint name ("" = not mapped)
  std::vector<std::string> signature;          // more joint names that identify the rig

  // Throws gp::Error naming `where` and the JSON path (e.g. "roles.left_hnd: unknown role").
  static RigMapping fromJson(const nlohmann::json& j, const std::string& where);
  static RigMapping load(const std::string& path);
  // True when every named joint (roles and signature) exists in `s`.
  bool matches(const Skeleton& s) const;
  int namedJointCount() const;
};

// The roles retargeting needs: pelvis, chest, head, and both arms' and legs' three joints.
bool hasRetargetRoles(const RigMapping& m);

// The folder of shipped mappings: GEPPETTO_SOURCE_DIR/motions/rigs.
std::string defaultRigDirectory();
// Every *.json in `dir`, sorted by name. Throws on a bad file (naming it) or duplicate names.
std::vector<RigMapping> loadRigMappings(const std::string& dir = defaultRigDirectory());
const RigMapping* findRig(const std::vector<RigMapping>& rigs, const std::string& name);
// The best matching rig for a skeleton (see above), or nullptr.
const RigMapping* detectRig(const Skeleton& s, const std::vector<RigMapping>& rigs);
// A copy of `s` with the joints' roles set from the mapping. Throws naming the first missing joint.
Skeleton applyRigMapping(const Skeleton& s, const RigMapping& m);

}  // namespace gp
