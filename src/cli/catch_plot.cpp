// geppetto catch-plot: runs the point-fielder ball-catching simulation of thesis 3.5.2 on a
// random launch and writes a top view of the fielder's and the ball's paths as SVG, like Figures
// 3.8, 3.12 and 3.15 (white: the fielder, red: the ball). Several --drag values run the same
// launch with each drag constant, as Figure 3.15 does; --launches N plots N launches.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "agents/random.h"
#include "cli/commands.h"
#include "comms/error.h"
#include "world/vision/ball_catching.h"

namespace gp::cli {
namespace {

using vision::CatchParams;
using vision::CatchResult;
using vision::CatchScenario;

struct Options {
  std::string strategy = "lot";
  uint64_t seed = 1;
  std::vector<float> drags{0.0f};
  std::optional<float> maxSpeed;
  float lookahead = 0.5f;
  int launches = 1;
  std::string out = "catch-plot.svg";
};

struct Run {
  CatchScenario scenario;
  float drag;
  CatchResult result;
};

// Fixed-precision number for the SVG (every value reaching it is finite).
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", std::isfinite(v) ? v : 0.0);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else o += c;
  }
  return o;
}

std::string svgPlot(const std::vector<Run>& runs, const Options& o) {
  // The view: the balls' paths, the fielders' starts and eyes at the crossing, plus a margin.
  // A fielder that runs far away (Chapman's end game) is cut off at the edge and its farthest
  // distance noted. Plain SVG (no clip paths, explicit attributes) so simple renderers draw it.
  float x0 = INFINITY, x1 = -INFINITY, z0 = INFINITY, z1 = -INFINITY;
  auto grow = [&](glm::vec3 p) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), z0 = std::min(z0, p.z), z1 = std::max(z1, p.z);
  };
  for (const Run& r : runs) {
    for (const auto& s : r.result.path) grow(s.ball);
    grow(r.scenario.fielderStart);
    grow(r.result.eyeAtCrossing);
  }
  const float margin = 4.0f;
  x0 -= margin, x1 += margin, z0 -= margin, z1 += margin;
  auto inView = [&](glm::vec3 p) { return p.x >= x0 && p.x <= x1 && p.z >= z0 && p.z <= z1; };
  float farthest = 0.0f;
  for (const Run& r : runs)
    for (const auto& s : r.result.path)
      if (!inView(s.fielder))
        farthest = std::max(farthest, glm::length(glm::vec2(s.fielder.x - r.scenario.landing.x, s.fielder.z - r.scenario.landing.z)));
  const float left = 70.0f, plotTop = 80.0f;
  const float scale = std::min(820.0f / (x1 - x0), 640.0f / (z1 - z0));  // pixels per metre; ranges are > 0
  const float plotW = (x1 - x0) * scale, plotH = (z1 - z0) * scale;
  const float W = std::max(960.0f, left + plotW + 30.0f);
  const int lines = 2 * static_cast<int>(runs.size()) + (farthest > 0.0f ? 1 : 0);
  const float H = plotTop + plotH + 70.0f + 16.0f * lines;
  // Top view, seen from above (y up, right-handed): x to the right, z down the page.
  auto sx = [&](float x) { return left + (x - x0) * scale; };
  auto sy = [&](float z) { return plotTop + (z - z0) * scale; };
  auto text = [&](std::ostringstream& s, float x, float y, const char* colour, int size, const std::string& t) {
    s << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" style=\"fill:" << colour << ";stroke:none\" font-size=\"" << size
      << "\" font-family=\"sans-serif\">" << escape(t) << "</text>\n";
  };
  auto line = [&](std::ostringstream& s, float ax, float ay, float bx, float by, const char* colour, float width) {
    s << "<line x1=\"" << num(ax) << "\" y1=\"" << num(ay) << "\" x2=\"" << num(bx) << "\" y2=\"" << num(by) << "\" stroke=\"" << colour
      << "\" stroke-width=\"" << num(width) << "\"/>\n";
  };

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(W) << "\" height=\"" << num(H) << "\" viewBox=\"0 0 " << num(W)
    << " " << num(H) << "\">\n";
  s << "<rect x=\"0\" y=\"0\" width=\"" << num(W) << "\" height=\"" << num(H) << "\" fill=\"#1e1e1e\"/>\n";
  text(s, left, 28, "#ffffff", 18,
       std::string("Ball catching: ") + (o.strategy == "chapman" ? "Chapman/Tresilian" : "linear optical trajectory") +
           " strategy, top view (seed " + std::to_string(o.seed) + ")");
  text(s, left, 48, "#cccccc", 12,
       "White: the fielder's path; red: the ball's. Dots every 0.5 s; red ring: where the ball falls through eye height; white x: the eye then.");
  text(s, left, 64, "#cccccc", 12,
       "Squares: launch (red) and fielder's start (white). " +
           (o.strategy == "lot" ? "Look-ahead " + num(o.lookahead) + " s; " : std::string("psi gain 200 m/s, c 100; ")) +
           (o.maxSpeed ? "max speed " + num(*o.maxSpeed) + " m/s." : std::string("no speed limit.")));
  // Grid every 5 m, labelled every 10 m.
  for (float g = std::ceil(x0 / 5.0f) * 5.0f; g <= x1; g += 5.0f) line(s, sx(g), sy(z0), sx(g), sy(z1), "#3c3c3c", 1.0f);
  for (float g = std::ceil(z0 / 5.0f) * 5.0f; g <= z1; g += 5.0f) line(s, sx(x0), sy(g), sx(x1), sy(g), "#3c3c3c", 1.0f);
  for (float g = std::ceil(x0 / 10.0f) * 10.0f; g <= x1; g += 10.0f) text(s, sx(g) - 8, sy(z1) + 15, "#999999", 11, std::to_string(static_cast<int>(g)));
  for (float g = std::ceil(z0 / 10.0f) * 10.0f; g <= z1; g += 10.0f) text(s, left - 36, sy(g) + 4, "#999999", 11, std::to_string(static_cast<int>(g)));
  text(s, sx(x1) - 40, sy(z1) + 30, "#999999", 11, "x (m)");
  text(s, left - 60, plotTop + 4, "#999999", 11, "z (m)");

  for (const Run& r : runs) {
    const auto& path = r.result.path;
    // A path as line segments between consecutive samples inside the view (plain lines: some
    // renderers, ImageMagick's among them, close long polylines). Points closer than 1.5 px to
    // the last drawn one are skipped.
    auto poly = [&](bool ball, const char* colour) {
      bool open = false;
      glm::vec2 last(0.0f);
      for (const auto& p : path) {
        const glm::vec3 q = ball ? p.ball : p.fielder;
        if (!inView(q)) {
          open = false;
          continue;
        }
        const glm::vec2 px(sx(q.x), sy(q.z));
        if (open && glm::length(px - last) < 1.5f && &p != &path.back()) continue;
        if (open) line(s, last.x, last.y, px.x, px.y, colour, 2.0f);
        open = true;
        last = px;
      }
    };
    poly(true, "#e03030");
    poly(false, "#ffffff");
    float next = 0.0f;
    for (const auto& p : path) {
      if (p.time + 1e-6f < next) continue;
      next += 0.5f;
      for (const auto& [q, colour] : {std::pair{p.ball, "#e03030"}, std::pair{p.fielder, "#ffffff"}})
        if (inView(q)) s << "<circle cx=\"" << num(sx(q.x)) << "\" cy=\"" << num(sy(q.z)) << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    }
    const glm::vec3 st = r.scenario.fielderStart, la = r.scenario.launch.from, bc = r.result.ballAtCrossing, ec = r.result.eyeAtCrossing;
    s << "<rect x=\"" << num(sx(st.x) - 5) << "\" y=\"" << num(sy(st.z) - 5) << "\" width=\"10\" height=\"10\" fill=\"#ffffff\"/>\n";
    s << "<rect x=\"" << num(sx(la.x) - 5) << "\" y=\"" << num(sy(la.z) - 5) << "\" width=\"10\" height=\"10\" fill=\"#e03030\"/>\n";
    s << "<circle cx=\"" << num(sx(bc.x)) << "\" cy=\"" << num(sy(bc.z)) << "\" r=\"8\" fill=\"none\" stroke=\"#e03030\" stroke-width=\"2\"/>\n";
    line(s, sx(ec.x) - 5, sy(ec.z) - 5, sx(ec.x) + 5, sy(ec.z) + 5, "#ffffff", 2.0f);
    line(s, sx(ec.x) - 5, sy(ec.z) + 5, sx(ec.x) + 5, sy(ec.z) - 5, "#ffffff", 2.0f);
  }
  // Scale bar: 5 m.
  const float by = plotTop + plotH + 40.0f;
  line(s, left, by, left + 5.0f * scale, by, "#cccccc", 3.0f);
  text(s, left + 5.0f * scale + 8, by + 4, "#cccccc", 12, "5 m");
  float ty = by + 24.0f;
  for (const Run& r : runs) {
    const auto& l = r.scenario.launch;
    char head[160];
    std::snprintf(head, sizeof head, "drag %g /m, launch %.1f m/s at %.0f deg elevation:", r.drag, l.speed, l.elevationDeg);
    text(s, left, ty, r.result.caught() ? "#9be59b" : "#ff9a9a", 12, head);
    text(s, left + 12, ty + 15, r.result.caught() ? "#9be59b" : "#ff9a9a", 11, r.result.summary());
    ty += 34.0f;
  }
  if (farthest > 0.0f)
    text(s, left, ty, "#ffcc66", 12, "The fielder's path leaves the plot: it runs up to " + num(farthest) + " m from where the ball comes down.");
  s << "</svg>\n";
  return s.str();
}

int runCatchPlot(const Options& o) {
  if (o.drags.empty()) throw Error("catch-plot: --drag needs at least one value");
  if (o.launches < 1 || o.launches > 50) throw Error("catch-plot: --launches must be in [1, 50]");
  CatchParams params;
  params.strategy = o.strategy == "chapman" ? vision::CatchStrategy::ChapmanTresilian : vision::CatchStrategy::LinearOpticalTrajectory;
  params.maxSpeed = o.maxSpeed;
  params.lot.lookahead = o.lookahead;
  std::vector<Run> runs;
  for (int k = 0; k < o.launches; ++k) {
    std::array<double, 5> u{};
    for (int i = 0; i < 5; ++i) u[i] = unitDouble(keyedRandom(o.seed, nameKey("catch-plot"), static_cast<uint64_t>(k), 0, static_cast<uint64_t>(i)));
    // The launch and the fielder's start come from the first drag value; the others re-fly it.
    const CatchScenario sc = vision::catchScenario(u, o.drags.front(), params.eyeHeight);
    for (float drag : o.drags) {
      Run r{sc, drag, {}};
      r.scenario.launch.drag = drag;
      r.result = vision::simulateCatch(r.scenario.launch, sc.fielderStart, params);
      std::cout << "launch " << k << ", drag " << drag << ": " << r.result.summary() << "\n";
      runs.push_back(std::move(r));
    }
  }
  const std::string svg = svgPlot(runs, o);
  std::ofstream f(o.out, std::ios::binary);
  if (!f || !(f << svg) || !(f.flush())) throw Error(o.out + ": cannot write the plot");
  std::cout << "wrote " << o.out << "\n";
  return kOk;
}

GP_COMMAND("catch-plot", "Simulate a fielder running to catch a ball (LOT or Chapman) and write a top-view SVG plot",
           [](CLI::App& sub) {
             auto o = std::make_shared<Options>();
             sub.add_option("--strategy", o->strategy, "lot (linear optical trajectory) or chapman (Chapman/Tresilian)")
                 ->check(CLI::IsMember({"lot", "chapman"}));
             sub.add_option("--seed", o->seed, "Random seed for the launch (default 1)");
             sub.add_option("--drag", o->drags, "Drag constant rho, 1/m, in [0, 1]; several values fly the same launch with each")
                 ->expected(1, 16);
             sub.add_option("--max-speed", o->maxSpeed, "Fastest the fielder can run, m/s (default: no limit)");
             sub.add_option("--lookahead", o->lookahead, "LOT look-ahead t, s, in [0.05, 5] (default 0.5)");
             sub.add_option("--launches", o->launches, "Number of launches to plot, [1, 50] (default 1)");
             sub.add_option("--out", o->out, "Output SVG file (default catch-plot.svg)");
             return [o]() { return runCatchPlot(*o); };
           });

}  // namespace
}  // namespace gp::cli
