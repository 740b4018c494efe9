// Fuzzes the BVH parser with small limits (so the fuzzer explores structure, not the allocator).
// Bad input must end in gp::Error; a clip that loads must be finite everywhere it is sampled.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "comms/error.h"
#include "mannequin/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  gp::BvhOptions opt;
  opt.maxJoints = 128;
  opt.maxFrames = 2000;
  opt.maxValues = 200'000;
  try {
    const gp::BvhClip c = gp::parseBvh(text, "fuzz.bvh", opt);
    if (c.clip.empty()) return 0;
    for (float t : {c.clip.startTime(), 0.5f * (c.clip.startTime() + c.clip.endTime()), c.clip.endTime()}) {
      if (!c.clip.sample(t).finite()) std::abort();
    }
  } catch (const gp::Error&) {
  }
  return 0;
}
