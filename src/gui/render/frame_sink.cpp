#include "gui/render/frame_sink.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "comms/error.h"

extern char** environ;

namespace gp::render {

namespace fs = std::filesystem;

namespace {

void checkSize(const Image& f, int w, int h, const std::string& where) {
  if (f.width != w || f.height != h || f.rgba.size() != size_t(w) * size_t(h) * 4)
    throw Error(where + ": frame is " + std::to_string(f.width) + "x" + std::to_string(f.height) + ", expected " +
                std::to_string(w) + "x" + std::to_string(h));
}

class PngSink : public FrameSink {
 public:
  PngSink(fs::path dir, int w, int h, int first) : dir_(std::move(dir)), w_(w), h_(h), first_(first) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (!fs::is_directory(dir_)) throw Error(dir_.string() + ": cannot create the output directory");
  }
  void write(const Image& f) override {
    checkSize(f, w_, h_, dir_.string());
    writePng(name(first_ + n_).string(), f);
    ++n_;
  }
  void close() override {}
  std::string description() const override {
    if (n_ == 0) return dir_.string() + " (no frames)";
    if (n_ == 1) return name(first_).string();
    return name(first_).string() + " .. " + name(first_ + n_ - 1).filename().string();
  }
  int framesWritten() const override { return n_; }

 private:
  fs::path name(int i) const {
    char buf[32];
    std::snprintf(buf, sizeof buf, "frame_%05d.png", i);
    return dir_ / buf;
  }
  fs::path dir_;
  int w_, h_, first_, n_ = 0;
};

class FfmpegSink : public FrameSink {
 public:
  FfmpegSink(std::string path, int w, int h, double fps) : path_(std::move(path)), w_(w), h_(h) {
    if (!haveProgram("ffmpeg")) throw Error(path_ + ": writing mp4 needs ffmpeg on PATH (Debian package ffmpeg)");
    const fs::path parent = fs::path(path_).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) throw Error(path_ + ": directory " + parent.string() + " does not exist");
    char logName[] = "/tmp/geppetto-ffmpeg-XXXXXX";
    const int logFd = mkstemp(logName);
    if (logFd < 0) throw Error(path_ + ": cannot make a temporary file for ffmpeg's messages");
    ::close(logFd);
    log_ = logName;
    char fpsText[32];
    std::snprintf(fpsText, sizeof fpsText, "%.6g", fps);
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                     "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-framerate", fpsText,
                                     "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                     "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
                                     "-movflags", "+faststart", path_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) throw Error(path_ + ": cannot make a pipe to ffmpeg");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_TRUNC, 0600);
    const int rc = posix_spawnp(&pid_, "ffmpeg", &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[0]);
    if (rc != 0) {
      ::close(fds[1]);
      std::remove(log_.c_str());
      throw Error(path_ + ": cannot start ffmpeg: " + std::strerror(rc));
    }
    fd_ = fds[1];
    fcntl(fd_, F_SETFD, FD_CLOEXEC);
    // A dying ffmpeg must turn into an error message here, not kill the process with SIGPIPE.
    oldPipe_ = std::signal(SIGPIPE, SIG_IGN);
  }
  ~FfmpegSink() override {
    try {
      close();
    } catch (...) {
    }
  }
  void write(const Image& f) override {
    checkSize(f, w_, h_, path_);
    if (fd_ < 0) throw Error(path_ + ": write after close");
    const uint8_t* p = f.rgba.data();
    size_t left = f.rgba.size();
    while (left > 0) {
      const ssize_t k = ::write(fd_, p, left);
      if (k < 0) {
        if (errno == EINTR) continue;
        close();  // throws with ffmpeg's message
        throw Error(path_ + ": ffmpeg stopped reading frames");
      }
      p += k;
      left -= size_t(k);
    }
    ++n_;
  }
  void close() override {
    if (fd_ < 0) return;
    ::close(fd_);
    fd_ = -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    std::signal(SIGPIPE, oldPipe_);
    std::ifstream in(log_);
    std::stringstream msg;
    msg << in.rdbuf();
    std::remove(log_.c_str());
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::string m = msg.str();
      while (!m.empty() && (m.back() == '\n' || m.back() == '\r')) m.pop_back();
      throw Error(path_ + ": ffmpeg failed" + (m.empty() ? std::string() : ": " + m));
    }
  }
  std::string description() const override { return path_; }
  int framesWritten() const override { return n_; }

 private:
  std::string path_, log_;
  int w_, h_, n_ = 0;
  int fd_ = -1;
  pid_t pid_ = 0;
  void (*oldPipe_)(int) = SIG_DFL;
};

bool endsWithMp4(const std::string& s) {
  if (s.size() < 4) return false;
  std::string e = s.substr(s.size() - 4);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e == ".mp4";
}

}  // namespace

bool haveProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const std::string p = dir + "/" + name;
    if (access(p.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::unique_ptr<FrameSink> openFrameSink(const std::string& out, int w, int h, double fps, int first) {
  if (out.empty()) throw Error("--out: give OUT.mp4 or DIR/");
  if (!(fps > 0.0) || fps > 1000.0) throw Error("frame sink: frames per second must be in (0, 1000]");
  if (out.back() == '/' || fs::is_directory(out)) return std::make_unique<PngSink>(fs::path(out), w, h, first);
  if (endsWithMp4(out)) return std::make_unique<FfmpegSink>(out, w, h, fps);
  throw Error("--out '" + out + "': expected a name ending in .mp4 or a directory ending in /");
}

}  // namespace gp::render
