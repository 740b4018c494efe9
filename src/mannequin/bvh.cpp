#include "mannequin/bvh.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <glm/gtc/quaternion.hpp>

#include "comms/error.h"

namespace gp {

namespace {

constexpr int kMaxDepth = 256;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

struct Tok {
  std::string_view text;
  int line = 0;
};

// Whitespace-separated tokens with their line numbers; braces are tokens of their own.
class Lexer {
 public:
  Lexer(std::string_view s, std::string name) : s_(s), name_(std::move(name)) {}
  bool next(Tok& t) {
    skip();
    if (pos_ >= s_.size()) {
      t = {{}, line_};
      return false;
    }
    const size_t b = pos_;
    if (s_[pos_] == '{' || s_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < s_.size() && !isSpace(s_[pos_]) && s_[pos_] != '{' && s_[pos_] != '}') ++pos_;
    }
    t = {s_.substr(b, pos_ - b), line_};
    return true;
  }
  bool peek(Tok& t) {
    const size_t p = pos_;
    const int l = line_;
    const bool ok = next(t);
    pos_ = p;
    line_ = l;
    return ok;
  }
  [[noreturn]] void fail(int line, const std::string& why) const { throw Error(name_ + ":" + std::to_string(line) + ": " + why); }
  int line() const { return line_; }
  size_t pos() const { return pos_; }
  std::string_view text() const { return s_; }
  void setPos(size_t p, int line) {
    pos_ = p;
    line_ = line;
  }
  const std::string& name() const { return name_; }

 private:
  void skip() {
    while (pos_ < s_.size() && isSpace(s_[pos_])) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view s_;
  std::string name_;
  size_t pos_ = 0;
  int line_ = 1;
};

std::string quoted(std::string_view s) {
  std::string q = "'";
  q.append(s.substr(0, 40));
  if (s.size() > 40) q += "...";
  return q + "'";
}

bool parseNumber(std::string_view tok, double& v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = b + tok.size();
  auto r = std::from_chars(b, e, v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}

struct RawJoint {
  std::string name;
  int parent = -1;
  int line = 0;
  glm::dvec3 offset{0.0};
  bool hasOffset = false;
  std::vector<BvhChannel> channels;
  bool hasEndSite = false;
  glm::dvec3 endSite{0.0};
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& name, const BvhOptions& o) : lx_(text, name), o_(o) {}

  void parseHierarchy() {
    Tok t;
    if (!lx_.next(t) || t.text != "HIERARCHY") lx_.fail(t.line, "expected 'HIERARCHY' at the start of the file, found " + (t.text.empty() ? std::string("the end of the file") : quoted(t.text)));
    if (!lx_.next(t) || t.text != "ROOT") lx_.fail(t.line, "expected 'ROOT' after HIERARCHY, found " + (t.text.empty() ? std::string("the end of the file") : quoted(t.text)));
    parseJoint(readName(t), -1, t.line, 0);
    Tok m;
    if (!lx_.next(m)) lx_.fail(m.line, "expected 'MOTION' after the hierarchy, found the end of the file");
    if (m.text == "ROOT") lx_.fail(m.line, "a second ROOT is not supported (one skeleton per file)");
    if (m.text == "}") lx_.fail(m.line, "unexpected '}' after the ROOT joint was closed (one '}' too many)");
    if (m.text != "MOTION") lx_.fail(m.line, "expected 'MOTION' after the hierarchy, found " + quoted(m.text));
  }

  void parseMotionHeader() {
    Tok t;
    if (!lx_.next(t) || t.text.substr(0, 6) != "Frames") lx_.fail(t.line, "expected 'Frames:' after MOTION");
    std::string_view rest = t.text.substr(6);
    if (rest.empty()) {
      Tok c;
      if (!lx_.next(c) || c.text.substr(0, 1) != ":") lx_.fail(c.line, "expected ':' after 'Frames'");
      rest = c.text.substr(1);
    } else if (rest.front() == ':') {
      rest.remove_prefix(1);
    } else {
      lx_.fail(t.line, "expected 'Frames:' after MOTION, found " + quoted(t.text));
    }
    Tok n;
    if (rest.empty()) {
      if (!lx_.next(n)) lx_.fail(n.line, "expected the frame count after 'Frames:'");
      rest = n.text;
    } else {
      n = t;
    }
    long long frames = 0;
    {
      std::string_view s = rest;
      auto r = std::from_chars(s.data(), s.data() + s.size(), frames);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size()) lx_.fail(n.line, "expected a whole number of frames after 'Frames:', found " + quoted(s));
    }
    if (frames < 0) lx_.fail(n.line, "negative frame count " + std::to_string(frames));
    if (frames == 0) lx_.fail(n.line, "'Frames: 0': a clip needs at least one frame");
    if (frames > o_.maxFrames)
      lx_.fail(n.line, std::to_string(frames) + " frames exceed the limit of " + std::to_string(o_.maxFrames) + " (BvhOptions::maxFrames)");
    frames_ = frames;
    if (static_cast<long double>(frames) * static_cast<long double>(channelCount_) > static_cast<long double>(o_.maxValues))
      lx_.fail(n.line, std::to_string(frames) + " frames x " + std::to_string(channelCount_) + " channels exceed the limit of " + std::to_string(o_.maxValues) + " values (BvhOptions::maxValues)");
    Tok a, b;
    if (!lx_.next(a) || a.text != "Frame") lx_.fail(a.line, "expected 'Frame Time:' after the frame count");
    if (!lx_.next(b) || b.text.substr(0, 5) != "Time:") lx_.fail(b.line, "expected 'Frame Time:' after the frame count");
    std::string_view v = b.text.substr(5);
    int vl = b.line;
    if (v.empty()) {
      Tok c;
      if (!lx_.next(c)) lx_.fail(c.line, "expected the frame time after 'Frame Time:'");
      v = c.text;
      vl = c.line;
    }
    double ft = 0;
    if (!parseNumber(v, ft)) lx_.fail(vl, "expected a number of seconds after 'Frame Time:', found " + quoted(v));
    if (!(ft > 0) || ft > 3600) lx_.fail(vl, "frame time " + std::string(v) + " s is not a positive duration");
    frameTime_ = ft;
    headerEndLine_ = vl;
  }

  void parseMotionData() {
    std::string_view s = lx_.text();
    size_t pos = lx_.pos();
    int line = lx_.line();
    // Move past the rest of the 'Frame Time' line.
    while (pos < s.size() && s[pos] != '\n') {
      if (!isSpace(s[pos])) lx_.fail(line, "unexpected " + quoted(s.substr(pos, 10)) + " after the frame time");
      ++pos;
    }
    const size_t nc = static_cast<size_t>(channelCount_);
    values_.assign(static_cast<size_t>(frames_) * nc, 0.0f);
    for (long long f = 0; f < frames_; ++f) {
      // Next non-blank line.
      size_t lineStart, lineEnd;
      for (;;) {
        if (pos >= s.size())
          lx_.fail(line, "the file ends after " + std::to_string(f) + " of the " + std::to_string(frames_) + " frames that 'Frames:' declares");
        if (s[pos] == '\n') {
          ++pos;
          ++line;
        }
        lineStart = pos;
        lineEnd = s.find('\n', pos);
        if (lineEnd == std::string_view::npos) lineEnd = s.size();
        bool blank = true;
        for (size_t i = lineStart; i < lineEnd; ++i)
          if (!isSpace(s[i])) blank = false;
        if (!blank) break;
        pos = lineEnd;
        if (pos >= s.size())
          lx_.fail(line, "the file ends after " + std::to_string(f) + " of the " + std::to_string(frames_) + " frames that 'Frames:' declares");
      }
      size_t count = 0;
      size_t i = lineStart;
      float* out = values_.data() + static_cast<size_t>(f) * nc;
      while (i < lineEnd) {
        while (i < lineEnd && isSpace(s[i])) ++i;
        if (i >= lineEnd) break;
        size_t b = i;
        while (i < lineEnd && !isSpace(s[i])) ++i;
        const std::string_view tok = s.substr(b, i - b);
        if (count >= nc)
          lx_.fail(line, "frame " + std::to_string(f) + " has more than the " + std::to_string(nc) + " values the CHANNELS declare");
        double v = 0;
        if (!parseNumber(tok, v)) lx_.fail(line, "expected a number for channel " + std::to_string(count + 1) + " of frame " + std::to_string(f) + ", found " + quoted(tok));
        out[count++] = static_cast<float>(v);
      }
      if (count < nc)
        lx_.fail(line, "frame " + std::to_string(f) + " has " + std::to_string(count) + " values, expected " + std::to_string(nc) + " (one per channel)");
      pos = lineEnd;
    }
    for (; pos < s.size(); ++pos) {
      if (s[pos] == '\n') ++line;
      else if (!isSpace(s[pos])) lx_.fail(line, "more motion data than the " + std::to_string(frames_) + " frames 'Frames:' declares");
    }
  }

  std::vector<RawJoint> joints_;
  int channelCount_ = 0;
  long long frames_ = 0;
  double frameTime_ = 0;
  int headerEndLine_ = 0;
  std::vector<float> values_;
  Lexer lx_;

 private:
  std::string readName(const Tok& kw) {
    std::string name;
    Tok t;
    while (lx_.peek(t) && t.line == kw.line && t.text != "{") {
      lx_.next(t);
      if (!name.empty()) name += ' ';
      name.append(t.text);
    }
    if (name.empty()) lx_.fail(kw.line, "expected a joint name after '" + std::string(kw.text) + "'");
    return name;
  }

  void readVec(glm::dvec3& v, const char* what, int line) {
    for (int i = 0; i < 3; ++i) {
      Tok t;
      if (!lx_.next(t)) lx_.fail(t.line, std::string("expected 3 numbers after ") + what + ", found the end of the file");
      double d = 0;
      if (!parseNumber(t.text, d)) lx_.fail(t.line, std::string("expected 3 numbers after ") + what + " (line " + std::to_string(line) + "), found " + quoted(t.text));
      v[i] = d;
    }
  }

  void parseJoint(std::string name, int parent, int line, int depth) {
    if (depth > kMaxDepth) lx_.fail(line, "joints nested deeper than " + std::to_string(kMaxDepth) + " levels");
    if (static_cast<int>(joints_.size()) >= o_.maxJoints)
      lx_.fail(line, "more than " + std::to_string(o_.maxJoints) + " joints (BvhOptions::maxJoints)");
    const int me = static_cast<int>(joints_.size());
    RawJoint j;
    j.name = std::move(name);
    j.parent = parent;
    j.line = line;
    joints_.push_back(std::move(j));
    Tok t;
    if (!lx_.next(t) || t.text != "{") lx_.fail(t.line, "expected '{' after joint '" + joints_[me].name + "', found " + (t.text.empty() ? std::string("the end of the file") : quoted(t.text)));
    const int openLine = t.line;
    bool sawChannels = false;
    for (;;) {
      if (!lx_.next(t))
        lx_.fail(t.line, "missing '}' closing joint '" + joints_[me].name + "' opened at line " + std::to_string(openLine) + " (the file ends)");
      RawJoint& J = joints_[static_cast<size_t>(me)];
      if (t.text == "}") break;
      if (t.text == "OFFSET") {
        readVec(J.offset, "OFFSET", t.line);
        J.hasOffset = true;
      } else if (t.text == "CHANNELS") {
        if (sawChannels) lx_.fail(t.line, "joint '" + J.name + "' has a second CHANNELS line");
        sawChannels = true;
        Tok n;
        lx_.next(n);
        int count = -1;
        auto r = std::from_chars(n.text.data(), n.text.data() + n.text.size(), count);
        if (r.ec != std::errc() || r.ptr != n.text.data() + n.text.size() || count < 0 || count > 6)
          lx_.fail(n.line, "expected a channel count 0..6 after CHANNELS, found " + quoted(n.text));
        unsigned seen = 0;
        for (int c = 0; c < count; ++c) {
          Tok ch;
          if (!lx_.next(ch)) lx_.fail(ch.line, "expected " + std::to_string(count) + " channel names after CHANNELS, found the end of the file");
          static const char* kNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
          int k = -1;
          for (int q = 0; q < 6; ++q)
            if (ch.text == kNames[q]) k = q;
          if (k < 0)
            lx_.fail(ch.line, "unknown channel " + quoted(ch.text) + " in joint '" + J.name + "'; expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation");
          if (seen & (1u << k)) lx_.fail(ch.line, "channel " + quoted(ch.text) + " listed twice in joint '" + J.name + "'");
          seen |= 1u << k;
          J.channels.push_back(static_cast<BvhChannel>(k));
        }
        channelCount_ += count;
      } else if (t.text == "JOINT") {
        if (!J.hasOffset) lx_.fail(t.line, "joint '" + J.name + "' has no OFFSET before its first child");
        parseJoint(readName(t), me, t.line, depth + 1);
      } else if (t.text == "End") {
        Tok s, b, o;
        if (!lx_.next(s) || s.text != "Site") lx_.fail(s.line, "expected 'Site' after 'End'");
        if (!lx_.next(b) || b.text != "{") lx_.fail(b.line, "expected '{' after 'End Site'");
        if (!lx_.next(o) || o.text != "OFFSET") lx_.fail(o.line, "expected OFFSET inside End Site");
        glm::dvec3 e;
        readVec(e, "OFFSET", o.line);
        Tok c;
        if (!lx_.next(c) || c.text != "}") lx_.fail(c.line, "missing '}' closing the End Site opened at line " + std::to_string(b.line) + ", found " + (c.text.empty() ? std::string("the end of the file") : quoted(c.text)));
        RawJoint& J2 = joints_[static_cast<size_t>(me)];
        if (J2.hasEndSite) lx_.fail(s.line, "joint '" + J2.name + "' has a second End Site");
        J2.hasEndSite = true;
        J2.endSite = e;
      } else if (t.text == "MOTION" || t.text == "ROOT") {
        lx_.fail(t.line, "missing '}' closing joint '" + J.name + "' opened at line " + std::to_string(openLine) + " (found " + quoted(t.text) + ")");
      } else {
        lx_.fail(t.line, "unexpected " + quoted(t.text) + " in joint '" + J.name + "'; expected OFFSET, CHANNELS, JOINT, End Site or '}'");
      }
    }
    if (!joints_[static_cast<size_t>(me)].hasOffset) lx_.fail(joints_[static_cast<size_t>(me)].line, "joint '" + joints_[static_cast<size_t>(me)].name + "' has no OFFSET");
  }

  const BvhOptions& o_;
};

glm::dquat axisRotation(BvhChannel c, double degrees) {
  const double h = glm::radians(degrees) * 0.5;
  const double s = std::sin(h), w = std::cos(h);
  switch (c) {
    case BvhChannel::Xrotation: return {w, s, 0, 0};
    case BvhChannel::Yrotation: return {w, 0, s, 0};
    default: return {w, 0, 0, s};
  }
}

float detectUnit(const std::vector<RawJoint>& js) {
  std::vector<glm::dvec3> pos(js.size());
  glm::dvec3 lo(1e300), hi(-1e300);
  for (size_t i = 0; i < js.size(); ++i) {
    pos[i] = (js[i].parent < 0 ? glm::dvec3(0.0) : pos[static_cast<size_t>(js[i].parent)]) + js[i].offset;
    lo = glm::min(lo, pos[i]);
    hi = glm::max(hi, pos[i]);
    if (js[i].hasEndSite) {
      lo = glm::min(lo, pos[i] + js[i].endSite);
      hi = glm::max(hi, pos[i] + js[i].endSite);
    }
  }
  const glm::dvec3 ext = hi - lo;
  const double size = std::max({ext.x, ext.y, ext.z});
  if (!(size > 0)) return 1.0f;
  const double units[] = {1.0, 0.01, 0.001, 0.0254, 0.056444};
  double best = 1.0, bestErr = 1e300;
  for (double u : units) {
    const double err = std::fabs(std::log(size * u / 1.7));
    if (err < bestErr) {
      bestErr = err;
      best = u;
    }
  }
  return static_cast<float>(best);
}

}  // namespace

const char* bvhChannelName(BvhChannel c) {
  static const char* kNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<int>(c)];
}

BvhClip parseBvh(std::string_view text, const std::string& name, const BvhOptions& o) {
  if (text.size() > o.maxBytes)
    throw Error(name + ": " + std::to_string(text.size()) + " bytes exceed the limit of " + std::to_string(o.maxBytes) + " (BvhOptions::maxBytes)");
  Parser p(text, name, o);
  p.parseHierarchy();
  p.parseMotionHeader();
  p.parseMotionData();

  const float unit = o.metresPerUnit > 0 ? o.metresPerUnit : detectUnit(p.joints_);
  Skeleton sk;
  std::vector<std::vector<BvhChannel>> channels;
  for (const auto& j : p.joints_) {
    const int i = sk.add(j.name, j.parent, glm::vec3(j.offset * static_cast<double>(unit)));
    sk.joints()[static_cast<size_t>(i)].hasEndSite = j.hasEndSite;
    sk.joints()[static_cast<size_t>(i)].endSite = glm::vec3(j.endSite * static_cast<double>(unit));
    channels.push_back(j.channels);
  }
  const size_t nj = p.joints_.size();
  const size_t nc = static_cast<size_t>(p.channelCount_);
  const size_t nf = static_cast<size_t>(p.frames_);

  // Frames as poses (file axes, metres).
  std::vector<Pose> poses(nf);
  for (size_t f = 0; f < nf; ++f) {
    Pose& pose = poses[f];
    pose.translation.resize(nj);
    pose.rotation.resize(nj);
    const float* v = p.values_.data() + f * nc;
    size_t c = 0;
    for (size_t j = 0; j < nj; ++j) {
      glm::dvec3 t = p.joints_[j].offset;
      glm::dquat q(1, 0, 0, 0);
      for (BvhChannel ch : p.joints_[j].channels) {
        const double x = v[c++];
        switch (ch) {
          case BvhChannel::Xposition: t.x = x; break;
          case BvhChannel::Yposition: t.y = x; break;
          case BvhChannel::Zposition: t.z = x; break;
          default: q = q * axisRotation(ch, x); break;
        }
      }
      pose.translation[j] = glm::vec3(t * static_cast<double>(unit));
      pose.rotation[j] = glm::normalize(glm::quat(q));
    }
  }

  UpAxis up = o.up;
  if (up == UpAxis::Auto) {
    const size_t samples = std::min<size_t>(32, nf);
    std::vector<float> ey, ez;
    std::vector<RigidTransform> w;
    for (size_t s = 0; s < samples; ++s) {
      const size_t f = samples == 1 ? 0 : s * (nf - 1) / (samples - 1);
      forwardKinematics(sk, poses[f], w);
      // The ROOT joint is left out: in a normal rig it is the hips, inside the body anyway, and a
      // static ROOT left at the origin while the body walks away (Bandai Namco) is not the body.
      glm::vec3 lo(1e30f), hi(-1e30f);
      for (size_t j = w.size() > 1 ? 1 : 0; j < w.size(); ++j) {
        const auto& x = w[j];
        lo = glm::min(lo, x.translation);
        hi = glm::max(hi, x.translation);
      }
      ey.push_back(hi.y - lo.y);
      ez.push_back(hi.z - lo.z);
    }
    std::nth_element(ey.begin(), ey.begin() + static_cast<long>(ey.size() / 2), ey.end());
    std::nth_element(ez.begin(), ez.begin() + static_cast<long>(ez.size() / 2), ez.end());
    up = ey[ey.size() / 2] >= ez[ez.size() / 2] ? UpAxis::Y : UpAxis::Z;
  }
  if (up == UpAxis::Z) {
    // -90 degrees about x takes +z to +y.
    const glm::quat r = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0));
    sk.joints()[0].offset = r * sk.joints()[0].offset;
    for (auto& pose : poses) {
      pose.translation[0] = r * pose.translation[0];
      pose.rotation[0] = glm::normalize(r * pose.rotation[0]);
    }
  }

  double ft = p.frameTime_;
  if (o.roundFrameRate) {
    const double fps = 1.0 / ft;
    const double r = std::round(fps);
    if (r >= 1 && std::fabs(fps - r) <= 0.005 * fps) ft = 1.0 / r;
  }

  BvhClip out;
  out.source = name;
  out.clip = MotionClip(std::move(sk));
  for (size_t f = 0; f < nf; ++f) out.clip.addKey(static_cast<float>(static_cast<double>(f) * ft), std::move(poses[f]));
  out.channels = std::move(channels);
  out.frameTime = ft;
  out.fileFrameTime = p.frameTime_;
  out.metresPerUnit = unit;
  out.up = up;
  return out;
}

BvhClip loadBvh(const std::string& path, const BvhOptions& o) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read the file (" + ec.message() + ")");
  if (size > o.maxBytes)
    throw Error(path + ": " + std::to_string(size) + " bytes exceed the limit of " + std::to_string(o.maxBytes) + " (BvhOptions::maxBytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file");
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) throw Error(path + ": could not read the whole file");
  return parseBvh(text, path, o);
}

glm::dvec3 eulerZYXDegrees(const glm::dquat& qin) {
  const glm::dmat3 m = glm::mat3_cast(glm::normalize(qin));
  const double r20 = m[0][2], r21 = m[1][2], r22 = m[2][2], r10 = m[0][1], r00 = m[0][0], r01 = m[1][0], r11 = m[1][1];
  double x, y, z;
  y = std::asin(std::clamp(-r20, -1.0, 1.0));
  if (std::fabs(r20) < 1.0 - 1e-12) {
    x = std::atan2(r21, r22);
    z = std::atan2(r10, r00);
  } else {
    x = 0;
    z = std::atan2(-r01, r11);
  }
  return glm::degrees(glm::dvec3(x, y, z));
}

std::string writeBvh(const Skeleton& s, const std::vector<Pose>& frames, double frameTime, const BvhWriteOptions& o) {
  if (frames.empty()) throw Error("writeBvh: no frames to write");
  if (!(frameTime > 0)) throw Error("writeBvh: frame time must be positive");
  const int n = s.size();
  std::vector<bool> posCh(static_cast<size_t>(n), false);
  posCh[0] = true;
  for (const auto& f : frames) {
    if (f.size() != n) throw Error("writeBvh: a frame has " + std::to_string(f.size()) + " joints, the skeleton " + std::to_string(n));
    if (!f.finite()) throw Error("writeBvh: a frame is not finite");
    for (int j = 1; j < n; ++j)
      if (glm::length(f.translation[static_cast<size_t>(j)] - s[j].offset) > 1e-7f) posCh[static_cast<size_t>(j)] = true;
  }
  std::string out;
  out.reserve(static_cast<size_t>(64 * n) + frames.size() * static_cast<size_t>(n) * 40);
  char buf[128];
  const int d = o.decimals;
  auto num = [&](double v) {
    if (std::fabs(v) < 0.5 * std::pow(10.0, -d)) v = 0;  // no "-0.000000"
    std::snprintf(buf, sizeof buf, "%.*f", d, v);
    out += buf;
  };
  out += "HIERARCHY\n";
  const auto kids = [&](int j) { return s.children(j); };
  std::function<void(int, int)> emit = [&](int j, int depth) {
    const std::string ind(static_cast<size_t>(depth), '\t');
    const Joint& J = s[j];
    out += ind + (J.parent < 0 ? "ROOT " : "JOINT ") + J.name + "\n" + ind + "{\n";
    glm::vec3 off = J.offset + (J.parent < 0 ? o.rootOffset : glm::vec3(0.0f));
    out += ind + "\tOFFSET ";
    num(off.x);
    out += ' ';
    num(off.y);
    out += ' ';
    num(off.z);
    out += '\n';
    out += ind + (posCh[static_cast<size_t>(j)] ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                                               : "\tCHANNELS 3 Zrotation Yrotation Xrotation\n");
    for (int c : kids(j)) emit(c, depth + 1);
    if (J.hasEndSite) {
      out += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET ";
      num(J.endSite.x);
      out += ' ';
      num(J.endSite.y);
      out += ' ';
      num(J.endSite.z);
      out += "\n" + ind + "\t}\n";
    }
    out += ind + "}\n";
  };
  emit(0, 0);
  out += "MOTION\nFrames: " + std::to_string(frames.size()) + "\n";
  std::snprintf(buf, sizeof buf, "Frame Time: %.9g\n", frameTime);
  out += buf;
  for (const auto& f : frames) {
    for (int j = 0; j < n; ++j) {
      const size_t k = static_cast<size_t>(j);
      if (posCh[k]) {
        const glm::vec3 t = f.translation[k] + (j == 0 ? o.rootOffset : glm::vec3(0.0f));
        num(t.x);
        out += ' ';
        num(t.y);
        out += ' ';
        num(t.z);
        out += ' ';
      }
      const glm::dvec3 e = eulerZYXDegrees(glm::dquat(f.rotation[k]));
      num(e.z);
      out += ' ';
      num(e.y);
      out += ' ';
      num(e.x);
      out += j + 1 < n ? ' ' : '\n';
    }
  }
  return out;
}

void saveBvhFrames(const std::string& path, const Skeleton& s, const std::vector<Pose>& frames, double frameTime,
                   const BvhWriteOptions& o) {
  const std::string text = writeBvh(s, frames, frameTime, o);
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open for writing");
  f << text;
  if (!f) throw Error(path + ": write failed");
}

void saveBvh(const std::string& path, const MotionClip& clip, double fps, const BvhWriteOptions& o) {
  if (clip.empty()) throw Error(path + ": the clip has no keys");
  if (!(fps > 0)) throw Error(path + ": fps must be positive");
  const int n = std::max(1, static_cast<int>(std::floor(clip.duration() * fps + 1e-3)) + 1);  // 1e-3: float durations
  std::vector<Pose> frames(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) clip.sample(clip.startTime() + static_cast<float>(i / fps), frames[static_cast<size_t>(i)]);
  saveBvhFrames(path, clip.skeleton(), frames, 1.0 / fps, o);
}

}  // namespace gp
