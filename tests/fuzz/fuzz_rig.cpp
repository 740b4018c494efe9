// Fuzzes the rig mapping loader: JSON text as RigMapping::load reads it, then fromJson. Bad input
// must end in gp::Error (or the JSON parser's own error, which load turns into one).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "comms/error.h"
#include "mannequin/rig_mapping.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;
  try {
    const gp::RigMapping m = gp::RigMapping::fromJson(j, "fuzz.json");
    (void)m.namedJointCount();
    (void)gp::hasRetargetRoles(m);
  } catch (const gp::Error&) {
  }
  return 0;
}
