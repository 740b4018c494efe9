#pragma once
// BVH (Biovision Hierarchy) import and export: the format the thesis imported captured motion in.
//
// Import reads any channel order per joint, 0..6 channels on any joint (position channels REPLACE
// the joint's OFFSET in that frame, as the Bandai Namco files need), End Sites, leaf joints
// without an End Site, any whitespace (tabs, CR, LF, mixed), numbers in any strtod form
// (".0083333", "-0.0000", "1e-10"). Euler angles become quaternions at once: the rotation of a
// joint is R = R(ch1) * R(ch2) * R(ch3) in the order the channels are listed.
//
// Units and up axis (unless given in BvhOptions), the documented heuristics:
//  * units: the largest side of the bounding box of the zero-rotation skeleton (OFFSETs and End
//    Sites) is taken to be a body of about 1.7 m; of the candidate units - metre, centimetre,
//    millimetre, inch, CMU unit (0.056444 m) - the one whose metric size is nearest 1.7 m in
//    ratio is chosen. A figure far from adult size (a toy, a giant) needs the unit given.
//  * up axis: over up to 32 frames spread through the clip, the median extent of the joint
//    positions along y is compared with that along z; the larger is up (x is never taken as up).
//    The ROOT joint itself is left out (a static ROOT at the origin is not the body).
//    A Z-up clip is turned into y up by a -90 degree rotation about x applied at the root.
//    Lying or crawling motion needs the axis given.
//  * frame time: 1/frameTime is rounded to the nearest whole rate when within 0.5 % of it
//    (0.0083333 s -> 120 fps); otherwise it is kept as it is.
// Every error names the file, the line and what was expected; a failed load returns nothing.
// Limits (file size, joint count, frame count, number of values) are checked before the memory
// for them is allocated.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mannequin/motion_clip.h"

namespace gp {

enum class BvhChannel : uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
const char* bvhChannelName(BvhChannel c);

enum class UpAxis : uint8_t { Auto, Y, Z };

struct BvhOptions {
  float metresPerUnit = 0.0f;       // metres per file unit; 0 = detect (heuristic above)
  UpAxis up = UpAxis::Auto;         // Auto = detect (heuristic above)
  bool roundFrameRate = true;       // round 1/frameTime to a whole rate when within 0.5 %
  uint64_t maxBytes = 256ull << 20; // file size limit (bytes, default 256 MiB)
  int maxJoints = 1024;             // ROOT + JOINT entries (default 1024)
  int64_t maxFrames = 1'000'000;    // Frames: value (default 1,000,000)
  int64_t maxValues = 64'000'000;   // Frames x channels (default 64 million)
};

struct BvhClip {
  std::string source;                              // file name (or the name given to parseBvh)
  MotionClip clip;                                 // metres, y up; keys at k * frameTime
  std::vector<std::vector<BvhChannel>> channels;   // per joint, as listed in the file
  double frameTime = 0.0;                          // seconds per frame (after rounding)
  double fileFrameTime = 0.0;                      // as written in the file
  float metresPerUnit = 1.0f;                      // the unit used (given or detected)
  UpAxis up = UpAxis::Y;                           // the file's up axis (given or detected)
  const Skeleton& skeleton() const { return clip.skeleton(); }
  int frameCount() const { return clip.keyCount(); }
};

// Reads a BVH file. Throws gp::Error "FILE:LINE: reason" on any problem.
BvhClip loadBvh(const std::string& path, const BvhOptions& options = {});
// Parses BVH text; `name` is used in error messages.
BvhClip parseBvh(std::string_view text, const std::string& name, const BvhOptions& options = {});

struct BvhWriteOptions {
  glm::vec3 rootOffset{0.0f};  // metres added to the root's translation (e.g. the mannequin's hip
                               // height, so an exported mannequin stands on y = 0)
  int decimals = 6;            // digits after the point for offsets (m) and angles (degrees)
};
// Writes frames of one skeleton as BVH text, one frame per pose, in metres and y up. The root gets
// six channels (Xposition Yposition Zposition Zrotation Yrotation Xrotation); another joint gets
// its three position channels too when its translation differs from its OFFSET in any frame.
std::string writeBvh(const Skeleton& s, const std::vector<Pose>& frames, double frameTime, const BvhWriteOptions& o = {});
// Samples `clip` at `fps` from its start to its end inclusive and writes the file.
void saveBvh(const std::string& path, const MotionClip& clip, double fps, const BvhWriteOptions& o = {});
void saveBvhFrames(const std::string& path, const Skeleton& s, const std::vector<Pose>& frames, double frameTime,
                   const BvhWriteOptions& o = {});

// Decomposes a rotation into ZYX Euler angles (degrees): q = Rz(z) * Ry(y) * Rx(x).
glm::dvec3 eulerZYXDegrees(const glm::dquat& q);  // returns (x, y, z)

}  // namespace gp
