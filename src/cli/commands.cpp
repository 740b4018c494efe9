#include "cli/commands.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "comms/error.h"

namespace gp::cli {

std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}

void addCommonOptions(CLI::App& sub, CommonOptions& o, unsigned which) {
  if (which & kFrames) sub.add_option("--frames", o.frames, "Frames to compute: N (0..N-1) or A:B (inclusive)");
  if (which & kSeed) sub.add_option("--seed", o.seed, "Override the scene's random seed");
  if (which & kSet) sub.add_option("--set", o.sets, "Override a comm: PATH=VALUE (repeatable)")->take_all();
  if (which & kOut) sub.add_option("--out", o.out, "Output path");
  sub.add_flag("--verbose", o.verbose, "Print detail with errors");
}

std::pair<int, int> parseFrames(const std::string& spec, int length) {
  if (spec.empty()) return {0, length - 1};
  auto toInt = [&](const std::string& s) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used != s.size() || s.empty()) throw Error("--frames: '" + spec + "' is not N or A:B");
    return v;
  };
  const size_t colon = spec.find(':');
  int a = 0, b = 0;
  if (colon == std::string::npos) {
    const int n = toInt(spec);
    if (n < 1) throw Error("--frames: need at least 1 frame, got " + spec);
    a = 0;
    b = n - 1;
  } else {
    a = toInt(spec.substr(0, colon));
    b = toInt(spec.substr(colon + 1));
  }
  if (a < 0 || b < a) throw Error("--frames: '" + spec + "' is not a range A:B with 0 <= A <= B");
  if (b >= length)
    throw Error("--frames: frame " + std::to_string(b) + " is beyond the scene's last frame " + std::to_string(length - 1));
  return {a, b};
}

int run(int argc, char** argv) {
  CLI::App app{"Geppetto: behavioural character animation based on vision and attention"};
  app.require_subcommand(0, 1);
  auto& cmds = registry();
  std::sort(cmds.begin(), cmds.end(), [](const Command& a, const Command& b) { return std::string(a.name) < b.name; });
  std::function<int()> chosen;
  std::vector<std::pair<CLI::App*, std::function<int()>>> subs;
  for (const auto& c : cmds) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    subs.emplace_back(sub, c.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "geppetto: " << e.what() << "\n";
    std::cerr << "Run 'geppetto --help' for the subcommands and their options.\n";
    return kUsage;
  }
  for (auto& [sub, fn] : subs)
    if (sub->parsed()) chosen = fn;
  if (!chosen) {
    // No subcommand: the viewer on the default scene (the `view` subcommand decides what to do
    // without a display).
    for (auto& [sub, fn] : subs)
      if (sub->get_name() == "view") chosen = fn;
    if (!chosen) {
      std::cout << app.help();
      return kOk;
    }
  }
  try {
    return chosen();
  } catch (const Error& e) {
    std::cerr << "geppetto: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "geppetto: internal error: " << e.what() << "\n";
    return kBadInput;
  }
}

}  // namespace gp::cli
