#include "agents/navigation/shared_walk_cycle.h"

#include <map>
#include <mutex>

#include "agents/body/motion_library.h"
#include "comms/error.h"

namespace gp {

std::shared_ptr<const WalkCycle> loadWalkCycleShared(const std::string& path) {
  // The clip cache already keys by file identity and modification time; a cycle is cached per clip.
  std::shared_ptr<const MotionClip> clip = loadMotionShared(path);
  struct Entry {
    std::weak_ptr<const MotionClip> clip;
    std::weak_ptr<const WalkCycle> cycle;
  };
  static std::mutex mutex;
  static std::map<const MotionClip*, Entry> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(clip.get()); it != cache.end()) {
    if (it->second.clip.lock() == clip)
      if (auto c = it->second.cycle.lock()) return c;
  }
  for (auto it = cache.begin(); it != cache.end();) it = it->second.clip.expired() ? cache.erase(it) : std::next(it);
  // The cycle keeps the clip alive through the entry's owner below, so the key cannot be reused
  // while the cycle is cached.
  struct Owned {
    std::shared_ptr<const MotionClip> clip;
    WalkCycle cycle;
  };
  auto owned = std::make_shared<Owned>(Owned{clip, WalkCycle::fromClip(*clip, {}, path)});
  std::shared_ptr<const WalkCycle> cycle(owned, &owned->cycle);
  cache[clip.get()] = Entry{clip, cycle};
  return cycle;
}

}  // namespace gp
