#include "cli/commands.h"

#include <cstdio>

namespace gp::cli {
int run(int, char**) {
  std::puts("geppetto: not yet");
  return 0;
}
}  // namespace gp::cli
