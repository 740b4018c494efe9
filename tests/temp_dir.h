#pragma once
// A fresh empty folder under the system's temporary folder, removed with everything in it (even
// after a test took away its permissions) when the object goes.
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace gp::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const char* prefix = "gp_test") {
    std::string t = (std::filesystem::temp_directory_path() / (std::string(prefix) + "_XXXXXX")).string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::permissions(path, std::filesystem::perms::owner_all, ec);
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace gp::test
