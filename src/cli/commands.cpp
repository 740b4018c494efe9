#include "cli/commands.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <typeinfo>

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

namespace {

// --verbose: detail under the one-line message. For an error that names a file and a place in it
// ("FILE: line L, column C: ...", "FILE:L: ..." or "FILE: JSON.PATH: ..."), the text of that line
// or the JSON value at that path, read again from the file; always the command that failed.
std::string quoteLine(const std::string& file, long line, long column) {
  std::ifstream in(file, std::ios::binary);
  std::string text;
  for (long i = 1; i <= line && std::getline(in, text); ++i) {
    if (i < line) continue;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.size() > 200) text = text.substr(0, 200) + "...";
    std::string out = "  line " + std::to_string(line) + ": " + text + "\n";
    if (column > 0 && static_cast<size_t>(column) <= text.size() + 1)
      out += std::string(8 + std::to_string(line).size() + static_cast<size_t>(column) - 1, ' ') + "^\n";
    return out;
  }
  return "";
}

// The value at a JSON path like objects[3].shape.box in `doc`, or nullptr when it is not there.
const nlohmann::json* atPath(const nlohmann::json& doc, const std::string& path) {
  const nlohmann::json* j = &doc;
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || !j->is_array()) return nullptr;
      size_t k = 0;
      try {
        k = std::stoul(path.substr(i + 1, close - i - 1));
      } catch (...) {
        return nullptr;
      }
      if (k >= j->size()) return nullptr;
      j = &(*j)[k];
      i = close + 1;
      continue;
    }
    const size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!j->is_object() || !j->contains(key)) return nullptr;
    j = &(*j)[key];
    i = end == std::string::npos ? path.size() : end;
  }
  return j;
}

std::string errorDetail(const std::string& what) {
  std::smatch m;
  static const std::regex lineCol(R"(^(.+?): line (\d+), column (\d+): )");
  static const std::regex fileLine(R"(^(.+?):(\d+): )");
  static const std::regex jsonPath(R"(^(.+?): ([A-Za-z_][A-Za-z0-9_]*(?:\[\d+\]|\.[A-Za-z0-9_\-]+)*): )");
  if (std::regex_search(what, m, lineCol)) return quoteLine(m[1], std::stol(m[2]), std::stol(m[3]));
  if (std::regex_search(what, m, fileLine)) return quoteLine(m[1], std::stol(m[2]), 0);
  if (std::regex_search(what, m, jsonPath)) {
    const std::string file = m[1], path = m[2];
    std::ifstream in(file, std::ios::binary);
    if (!in) return "";
    const nlohmann::json doc = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return "";
    const nlohmann::json* v = atPath(doc, path);
    if (!v) return "  " + path + " is not in the file (a required entry is missing)\n";
    std::string text = v->dump();
    if (text.size() > 200) text = text.substr(0, 200) + "...";
    return "  " + path + " is: " + text + "\n";
  }
  return "";
}

std::string commandLine(int argc, char** argv) {
  std::string s = "  command:";
  for (int i = 0; i < argc; ++i) s += std::string(" ") + (i == 0 ? "geppetto" : argv[i]);
  return s + "\n";
}

bool wantsVerbose(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--verbose") == 0) return true;
  return false;
}

}  // namespace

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
    // One line; --verbose adds the command and the help of the subcommand it was meant for.
    CLI::App* meant = &app;
    for (auto& [sub, fn] : subs)
      if (sub->parsed()) meant = sub;
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << "geppetto: " << what << " (run 'geppetto " << (meant == &app ? "" : meant->get_name() + " ")
              << "--help' for the options)\n";
    if (wantsVerbose(argc, argv)) std::cerr << commandLine(argc, argv) << meant->help();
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
  const bool verbose = wantsVerbose(argc, argv);
  try {
    return chosen();
  } catch (const Error& e) {
    std::cerr << "geppetto: " << e.what() << "\n";
    if (verbose) std::cerr << errorDetail(e.what()) << commandLine(argc, argv);
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "geppetto: internal error: " << e.what() << "\n";
    if (verbose) std::cerr << "  (" << typeid(e).name() << ")\n" << commandLine(argc, argv);
    return kBadInput;
  }
}

}  // namespace gp::cli
