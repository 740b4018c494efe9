#pragma once
// Where the SteerSuite test cases live: $GEPPETTO_SHARED/steersuite/testcases (ctest sets it),
// else the shared folder beside the repository. They are external GPLv3 data, read in place.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace gp_test {
inline std::filesystem::path steersuiteDir() {
  const char* env = std::getenv("GEPPETTO_SHARED");
  const std::filesystem::path shared = env && *env ? std::filesystem::path(env) : std::filesystem::path(GEPPETTO_SOURCE_DIR) / ".." / "shared";
  return shared / "steersuite" / "testcases";
}
inline std::string steersuiteCase(const std::string& name) { return (steersuiteDir() / name).string(); }
}  // namespace gp_test
