// geppetto bench [BENCHMARK OPTIONS...]: runs the project's Google Benchmark suite
// (the geppetto_bench program built beside this one), passing the options through, e.g.
// `geppetto bench --benchmark_filter=BM_AdvanceFrame`.
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "cli/commands.h"

namespace gp::cli {
namespace {

std::filesystem::path benchProgram() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  for (const fs::path& p : {self.parent_path() / "geppetto_bench", self.parent_path().parent_path() / "tests" / "geppetto_bench"})
    if (fs::exists(p, ec)) return p;
  return {};
}

GP_COMMAND("bench", "Run the benchmark suite (options are passed to Google Benchmark)", [](CLI::App& sub) {
  sub.allow_extras();
  sub.prefix_command();
  return [&sub]() -> int {
    const auto prog = benchProgram();
    if (prog.empty()) {
      std::cerr << "geppetto bench: the geppetto_bench program was not built next to geppetto\n";
      return kBadInput;
    }
    std::vector<std::string> a = {prog.string()};
    for (const auto& s : sub.remaining()) a.push_back(s);
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::cerr << "geppetto bench: cannot run " << prog << "\n";
    return kBadInput;
  };
});

}  // namespace
}  // namespace gp::cli
