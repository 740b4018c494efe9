#pragma once
// The walk cycle of a walking clip, cut and measured once per file and shared by every actor that
// walks with it (a thousand actors on motions/walk.bvh hold one WalkCycle). Like the clip cache
// (motion_library.h) it holds weak references, so a cycle nobody uses is freed and an edited file is
// read again.
#include <memory>
#include <string>

#include "agents/walking/walk_cycle.h"

namespace gp {

// The cycle of the BVH file at `path` (already resolved), imported onto the mannequin. Throws
// gp::Error naming the file when it cannot be read or has fewer than three footfalls. Thread-safe.
std::shared_ptr<const WalkCycle> loadWalkCycleShared(const std::string& path);

}  // namespace gp
