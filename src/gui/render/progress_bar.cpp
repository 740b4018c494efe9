#include "gui/render/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace gp::render {

namespace {
std::string clock(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}
}  // namespace

ProgressBar::ProgressBar(std::string label, int total, std::FILE* out)
    : label_(std::move(label)), total_(std::max(1, total)), out_(out), enabled_(out && isatty(fileno(out))),
      start_(std::chrono::steady_clock::now()), lastDraw_(start_ - std::chrono::seconds(1)) {}

std::string ProgressBar::text(int done, double seconds, int width) const {
  done = std::clamp(done, 0, total_);
  const int filled = int(std::lround(double(width) * done / total_));
  std::string bar(size_t(filled), '#');
  bar.append(size_t(width - filled), '.');
  const double fps = seconds > 0 ? done / seconds : 0.0;
  const double left = (done > 0 && fps > 0) ? (total_ - done) / fps : -1.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s [%s] %d/%d frames  %.1f fps  %s left", label_.c_str(), bar.c_str(), done,
                total_, fps, clock(left).c_str());
  return buf;
}

void ProgressBar::update(int done) {
  last_ = done;
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - lastDraw_ < std::chrono::milliseconds(100)) return;
  lastDraw_ = now;
  const double s = std::chrono::duration<double>(now - start_).count();
  std::fprintf(out_, "\r%s\x1b[K", text(done, s).c_str());
  std::fflush(out_);
}

void ProgressBar::finish() {
  if (finished_) return;
  if (enabled_) {
    lastDraw_ = std::chrono::steady_clock::time_point{};
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(out_, "\r%s\x1b[K\n", text(last_, s).c_str());
    std::fflush(out_);
  }
  finished_ = true;
}

}  // namespace gp::render
