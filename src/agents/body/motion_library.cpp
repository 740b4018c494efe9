#include "agents/body/motion_library.h"

#include <filesystem>
#include <map>
#include <mutex>

#include "comms/error.h"
#include "mannequin/retarget.h"

namespace gp {

std::shared_ptr<const MotionClip> loadMotionShared(const std::string& path, const std::string& rig) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(fs::path(path), ec);
  const std::string name = ec ? path : canon.string();
  const auto size = fs::file_size(name, ec);
  if (ec) throw Error(path + ": cannot read the motion file (" + ec.message() + ")");
  const auto stamp = fs::last_write_time(name, ec).time_since_epoch().count();
  const std::string key = name + '\n' + rig + '\n' + std::to_string(size) + '\n' + std::to_string(stamp);

  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const MotionClip>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end())
    if (auto clip = it->second.lock()) return clip;
  // Forget expired entries so the map does not grow with every edit of a file.
  for (auto it = cache.begin(); it != cache.end();) it = it->second.expired() ? cache.erase(it) : std::next(it);
  auto clip = std::make_shared<const MotionClip>(importMotion(path, loadRigMappings(), rig, Skeleton::mannequin()));
  if (clip->empty()) throw Error(path + ": the motion has no frames");
  cache[key] = clip;
  return clip;
}

}  // namespace gp
