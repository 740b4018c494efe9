#pragma once
// Errors for bad data: a returned/thrown message that names the place and the reason.
// Programmer misuse (calling an edit while a frame is being computed, say) is an assert instead.
#include <stdexcept>
#include <string>

namespace gp {

// Thrown for bad input: a file, a path inside it and a reason, or a comm's path and a reason.
// Whoever throws it has changed nothing.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace gp
