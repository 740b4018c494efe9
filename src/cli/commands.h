#pragma once
// The geppetto command's subcommands. Each subcommand is one file in src/cli/ that registers
// itself with GP_COMMAND; this keeps the command a thin client of the library and lets each
// subcommand be written without touching the others.
//
// Exit status everywhere: 0 success, 1 bad input file (or a failure while running), 2 bad usage.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gp::cli {

enum Exit : int { kOk = 0, kBadInput = 1, kUsage = 2 };

// Options that mean the same in every subcommand. A subcommand adds the ones it takes.
struct CommonOptions {
  std::string frames;              // "--frames N" (0..N-1) or "--frames A:B" (A..B inclusive)
  std::optional<uint64_t> seed;    // "--seed S" overrides the scene's seed
  std::vector<std::string> sets;   // "--set PATH=VALUE", repeatable
  std::string out;                 // "--out PATH"
  bool verbose = false;            // "--verbose": detail with errors
};
enum CommonFlags : unsigned { kFrames = 1, kSeed = 2, kSet = 4, kOut = 8 };
void addCommonOptions(CLI::App& sub, CommonOptions& opts, unsigned which);

// Parses --frames against a scene length: returns {first, last} inclusive, or throws gp::Error.
std::pair<int, int> parseFrames(const std::string& spec, int length);

// A subcommand: `setup` adds its options to `sub` and returns the function that runs it.
struct Command {
  const char* name;
  const char* help;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};
std::vector<Command>& registry();
struct Registrar {
  explicit Registrar(Command c) { registry().push_back(std::move(c)); }
};
#define GP_CAT2(a, b) a##b
#define GP_CAT(a, b) GP_CAT2(a, b)
#define GP_COMMAND(name, help, ...) static ::gp::cli::Registrar GP_CAT(gp_cmd_, __LINE__)({name, help, __VA_ARGS__})

int run(int argc, char** argv);

}  // namespace gp::cli
