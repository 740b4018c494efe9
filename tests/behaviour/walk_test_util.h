#pragma once
// Shared helpers for the walking tests: the walking clips of the issue, loaded once per process.
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "agents/walking/walk_cycle.h"
#include "mannequin/retarget.h"

namespace gp::walktest {

struct WalkFile {
  const char* name;      // short name for messages
  const char* path;      // relative to GEPPETTO_SHARED/mocap, or to the repository for the project's walk
  float startTime;       // seconds skipped (T-pose, blend-in)
  float referenceSpeed;  // m/s in the source's own size (SOURCES.md), 0 = none given
  int referenceSwaps;    // foot swaps SOURCES.md counts, 0 = none given
  bool project;          // the project's motions/walk.bvh
};

inline const WalkFile kWalks[] = {
    {"walk.bvh", "motions/walk.bvh", 0.0f, 1.0f, 7, true},
    {"02_01", "cmu-motionbuilder/02_01.bvh", 1.0f / 120.0f, 1.17f, 5, false},
    {"12_03", "cmu-motionbuilder/12_03.bvh", 1.0f / 120.0f, 0.85f, 7, false},
    {"02_02", "cmu-daz/02_02.bvh", 5.0f / 120.0f, 0.0f, 5, false},
    {"sfu", "sfu/0005_Walking001.bvh", 0.0f, 0.85f, 3, false},
    {"bandai", "bandai-namco/dataset-2_walk_normal_001.bvh", 0.0f, 1.22f, 15, false},
};

inline std::string walkPath(const WalkFile& w) {
  if (w.project) return std::string(GEPPETTO_SOURCE_DIR) + "/" + w.path;
  const char* env = std::getenv("GEPPETTO_SHARED");
  if (!env) return {};
  const std::filesystem::path p = std::filesystem::path(env) / "mocap" / w.path;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

// The clip imported onto the mannequin (cached: importing is the slow part). Null when absent.
inline std::shared_ptr<const MotionClip> walkClip(const WalkFile& w, RetargetReport* rep = nullptr) {
  static std::map<std::string, std::pair<std::shared_ptr<const MotionClip>, RetargetReport>> cache;
  const std::string path = walkPath(w);
  if (path.empty()) return nullptr;
  auto it = cache.find(path);
  if (it == cache.end()) {
    static const auto rigs = loadRigMappings();
    RetargetReport r;
    auto clip = std::make_shared<const MotionClip>(importMotion(path, rigs, "", Skeleton::mannequin(), {}, &r));
    it = cache.emplace(path, std::make_pair(clip, r)).first;
  }
  if (rep) *rep = it->second.second;
  return it->second.first;
}

inline const WalkCycle& walkCycle(const WalkFile& w) {
  static std::map<std::string, WalkCycle> cache;
  auto it = cache.find(w.name);
  if (it == cache.end()) {
    WalkCycleOptions o;
    o.straighten.startTime = w.startTime;
    it = cache.emplace(w.name, WalkCycle::fromClip(*walkClip(w), o, w.name)).first;
  }
  return it->second;
}

}  // namespace gp::walktest
