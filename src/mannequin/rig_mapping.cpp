#include "mannequin/rig_mapping.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "comms/error.h"

namespace gp {

RigMapping RigMapping::fromJson(const nlohmann::json& j, const std::string& where) {
  RigMapping m;
  if (!j.is_object()) throw Error(where + ": a rig mapping is a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "name" && it.key() != "description" && it.key() != "roles" && it.key() != "signature")
      throw Error(where + ": " + it.key() + ": unknown key (expected name, description, roles, signature)");
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty())
    throw Error(where + ": name: a non-empty string is required");
  m.name = j["name"].get<std::string>();
  if (j.contains("description")) {
    if (!j["description"].is_string()) throw Error(where + ": description: must be a string");
    m.description = j["description"].get<std::string>();
  }
  if (!j.contains("roles") || !j["roles"].is_object()) throw Error(where + ": roles: an object {role: joint name} is required");
  for (auto it = j["roles"].begin(); it != j["roles"].end(); ++it) {
    const auto role = roleFromName(it.key());
    if (!role) throw Error(where + ": roles." + it.key() + ": unknown role (roles are pelvis, spine, chest, neck, head, left_eye, ..., right_toe)");
    if (!it.value().is_string() || it.value().get<std::string>().empty())
      throw Error(where + ": roles." + it.key() + ": must be a joint name (a non-empty string)");
    m.joints[static_cast<size_t>(*role)] = it.value().get<std::string>();
  }
  if (j.contains("signature")) {
    if (!j["signature"].is_array()) throw Error(where + ": signature: must be an array of joint names");
    for (size_t i = 0; i < j["signature"].size(); ++i) {
      if (!j["signature"][i].is_string()) throw Error(where + ": signature[" + std::to_string(i) + "]: must be a string");
      m.signature.push_back(j["signature"][i].get<std::string>());
    }
  }
  return m;
}

RigMapping RigMapping::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the rig mapping");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // parse_error for bad syntax, out_of_range for a number beyond double's range: both are the
    // file's fault, so both get the file's name.
    throw Error(path + ": not valid JSON (" + e.what() + ")");
  }
  return fromJson(j, path);
}

bool RigMapping::matches(const Skeleton& s) const {
  for (const auto& n : joints)
    if (!n.empty() && s.find(n) < 0) return false;
  for (const auto& n : signature)
    if (s.find(n) < 0) return false;
  return true;
}

int RigMapping::namedJointCount() const {
  int n = static_cast<int>(signature.size());
  for (const auto& j : joints) n += j.empty() ? 0 : 1;
  return n;
}

bool hasRetargetRoles(const RigMapping& m) {
  for (Role r : {Role::Pelvis, Role::Chest, Role::Head, Role::LeftUpperArm, Role::LeftForearm, Role::LeftHand, Role::RightUpperArm,
                 Role::RightForearm, Role::RightHand, Role::LeftThigh, Role::LeftShin, Role::LeftFoot, Role::RightThigh, Role::RightShin,
                 Role::RightFoot})
    if (m.joints[static_cast<size_t>(r)].empty()) return false;
  return true;
}

std::string defaultRigDirectory() { return std::string(GEPPETTO_SOURCE_DIR) + "/motions/rigs"; }

std::vector<RigMapping> loadRigMappings(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<RigMapping> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir + ": the rig mapping folder does not exist");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    RigMapping m = RigMapping::load(f);
    if (findRig(out, m.name)) throw Error(f + ": name: '" + m.name + "' is already used by another mapping in " + dir);
    out.push_back(std::move(m));
  }
  std::sort(out.begin(), out.end(), [](const RigMapping& a, const RigMapping& b) { return a.name < b.name; });
  return out;
}

const RigMapping* findRig(const std::vector<RigMapping>& rigs, const std::string& name) {
  for (const auto& r : rigs)
    if (r.name == name) return &r;
  return nullptr;
}

const RigMapping* detectRig(const Skeleton& s, const std::vector<RigMapping>& rigs) {
  const RigMapping* best = nullptr;
  for (const auto& r : rigs)
    if (r.matches(s) && (!best || r.namedJointCount() > best->namedJointCount())) best = &r;
  return best;
}

Skeleton applyRigMapping(const Skeleton& s, const RigMapping& m) {
  Skeleton out = s;
  for (auto& j : out.joints()) j.role = Role::None;
  for (int r = 0; r < kRoleCount; ++r) {
    const std::string& n = m.joints[static_cast<size_t>(r)];
    if (n.empty()) continue;
    const int j = out.find(n);
    if (j < 0) throw Error("rig mapping '" + m.name + "': roles." + roleName(static_cast<Role>(r)) + ": the skeleton has no joint '" + n + "'");
    out.setRole(j, static_cast<Role>(r));
  }
  return out;
}

}  // namespace gp
