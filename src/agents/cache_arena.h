#pragma once
// CacheArena: the memory the frame cache keeps its frames in. A computed frame is stored once and
// kept for long, so the cache grows by a frame's bytes every frame (about 1 MB at 1,000 actors).
// Fresh memory is what costs (first touching a page is a fault, and on this project's virtual
// machines one of 1-20 us). The arena hands out spans of large mappings, keeps freed spans' pages
// for reuse, and hands the whole pages of freed spans back to the system at once when too many lie
// free, so the memory held follows what the cache holds however the frames it evicts are
// scattered. Spans are 16-byte aligned; freed spans are merged with free neighbours and reused
// best fit, their pages kept for that until more than `keep` bytes lie free (the cache's steady
// state under a budget frees a frame's bytes and takes as many again every frame: handing them back
// at once would fault them in again). Not thread-safe (the cache has one writer).
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <vector>

namespace gp {

class CacheArena {
 public:
  // regionBytes: the size of each mapping (rounded up to 2 MB; a larger request gets a mapping of
  // its own size, rounded likewise).
  explicit CacheArena(size_t regionBytes = size_t{64} << 20);
  // keepBytes: freed bytes kept mapped for reuse before every free page is handed back (and
  // empty mappings unmapped); 0 hands them back at every release.
  void setKeep(size_t keepBytes) { keep_ = keepBytes; }
  void trim();  // hands back every free page now
  ~CacheArena();
  CacheArena(const CacheArena&) = delete;
  CacheArena& operator=(const CacheArena&) = delete;

  // A span of at least n bytes (n > 0), or nullptr for n == 0. Its size is n rounded up to 16.
  uint8_t* allocate(size_t n);
  // Gives back a span from allocate(n) (the same n).
  void release(uint8_t* p, size_t n);

  static size_t rounded(size_t n) { return (n + 15) & ~size_t{15}; }
  size_t liveBytes() const { return live_; }        // bytes handed out and not given back
  size_t mappedBytes() const { return mapped_; }    // address space held (not all of it resident)
  size_t regions() const { return regions_.size(); }

 private:
  struct Region {
    uint8_t* base = nullptr;
    size_t size = 0;
    size_t live = 0;                // bytes handed out now
    std::map<size_t, size_t> free;  // offset -> length of its free spans, merged (at first one
                                    // span, the whole region)
  };
  using FreeKey = std::tuple<size_t, uintptr_t, size_t>;  // length, region base, offset: best fit first

  Region* newRegion(size_t atLeast);
  void unmap(Region* r);
  void addFree(Region& r, size_t off, size_t len);
  void takeFree(Region& r, std::map<size_t, size_t>::iterator it);
  Region* regionOf(const uint8_t* p);

  size_t regionBytes_, keep_ = size_t{256} << 20;
  std::vector<std::unique_ptr<Region>> regions_;
  std::map<const uint8_t*, Region*> byBase_;
  std::set<FreeKey> bySize_;  // every free span of every region
  size_t live_ = 0, mapped_ = 0, freedSinceTrim_ = 0;
};

}  // namespace gp
