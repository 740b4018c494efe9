// The headless renderer seen from outside: pictures whose pixels are where the camera says,
// the mp4/PNG outputs, and the camera maths they rest on.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdio>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <string>

#include "comms/error.h"
#include "gui/render/camera.h"
#include "gui/render/frame_sink.h"
#include "gui/render/headless_renderer.h"
#include "gui/render/renderer.h"

namespace gp::render {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 160, kH = 120;

// One shared context per test process: creating one costs tens of milliseconds.
HeadlessRenderer& headless() {
  static HeadlessRenderer r(kW, kH, 4);
  return r;
}

Camera frontCamera() {
  Camera c;
  c.eye = {0.0f, 1.0f, 5.0f};
  c.target = {0.0f, 0.5f, 0.0f};
  c.fovyDeg = 45.0f;
  return c;
}

RenderScene boxScene(glm::vec3 boxCentre, bool grid = false) {
  RenderScene s;
  s.camera = frontCamera();
  s.background = {0.2f, 0.4f, 0.6f};
  s.grid = grid;
  s.items.push_back({makeBox(glm::vec3(0.5f)), glm::translate(glm::mat4(1.0f), boxCentre), {0.9f, 0.1f, 0.1f}, false, 7});
  return s;
}

bool isBackground(glm::u8vec4 p, glm::vec3 bg) {
  return std::abs(p.r - bg.r * 255.0f) <= 1.5f && std::abs(p.g - bg.g * 255.0f) <= 1.5f &&
         std::abs(p.b - bg.b * 255.0f) <= 1.5f && p.a == 255;
}
bool isRed(glm::u8vec4 p) { return p.r > 60 && p.r > 3 * p.g && p.r > 3 * p.b; }

glm::ivec2 pixelOf(const Camera& c, glm::vec3 w) {
  const auto p = projectToPixel(c, w, {kW, kH});
  EXPECT_TRUE(p.has_value());
  return glm::ivec2(*p);
}

TEST(HeadlessRender, EmptySceneIsBackgroundEverywhere) {
  RenderScene s;
  s.grid = false;
  s.background = {0.25f, 0.5f, 0.75f};
  const Image im = headless().render(s);
  ASSERT_EQ(im.width, kW);
  ASSERT_EQ(im.height, kH);
  for (int y = 0; y < kH; y += 7)
    for (int x = 0; x < kW; x += 7) ASSERT_TRUE(isBackground(im.at(x, y), s.background)) << x << "," << y;
}

TEST(HeadlessRender, BoxAppearsWhereTheProjectionSaysAndNowhereElse) {
  const RenderScene s = boxScene({0.0f, 0.5f, 0.0f});
  const Image im = headless().render(s);
  // Screen rectangle of the box's eight corners.
  glm::ivec2 lo(kW, kH), hi(0, 0);
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 c(i & 1 ? 0.5f : -0.5f, i & 2 ? 1.0f : 0.0f, i & 4 ? 0.5f : -0.5f);
    const glm::ivec2 p = pixelOf(s.camera, c);
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  ASSERT_GT(hi.x - lo.x, 20);  // the box is big enough on screen for the checks to mean something
  const glm::ivec2 centre = pixelOf(s.camera, {0.0f, 0.5f, 0.5f});  // centre of the front face
  EXPECT_TRUE(isRed(im.at(centre.x, centre.y)));
  int red = 0, outsideRed = 0, outsideNotBg = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool inside = x >= lo.x - 1 && x <= hi.x + 1 && y >= lo.y - 1 && y <= hi.y + 1;
      const auto p = im.at(x, y);
      if (isRed(p)) ++red;
      if (!inside) {
        outsideRed += isRed(p);
        outsideNotBg += !isBackground(p, s.background);
      }
    }
  EXPECT_EQ(outsideRed, 0);
  EXPECT_EQ(outsideNotBg, 0);
  // The box covers most of its bounding rectangle (a box seen nearly face-on).
  EXPECT_GT(red, (hi.x - lo.x) * (hi.y - lo.y) / 2);
}

TEST(HeadlessRender, MovingTheBoxRightMovesItsPixelsRight) {
  const Image a = headless().render(boxScene({-1.0f, 0.5f, 0.0f}));
  const Image b = headless().render(boxScene({1.0f, 0.5f, 0.0f}));
  auto meanX = [](const Image& im) {
    double sx = 0, n = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        if (isRed(im.at(x, y))) sx += x, n += 1;
    return n > 0 ? sx / n : -1.0;
  };
  const double xa = meanX(a), xb = meanX(b);
  ASSERT_GT(xa, 0);
  ASSERT_GT(xb, 0);
  const Camera c = frontCamera();
  const double expectA = pixelOf(c, {-1.0f, 0.5f, 0.5f}).x, expectB = pixelOf(c, {1.0f, 0.5f, 0.5f}).x;
  EXPECT_NEAR(xa, expectA, 4.0);
  EXPECT_NEAR(xb, expectB, 4.0);
}

TEST(HeadlessRender, LitFaceFacingTheLightIsBrighterThanOneFacingAway) {
  RenderScene s = boxScene({0.0f, 0.5f, 0.0f});
  s.lightDirection = {0.0f, 0.0f, 1.0f};  // towards the camera: the front face is fully lit
  const glm::ivec2 c = pixelOf(s.camera, {0.0f, 0.5f, 0.5f});
  const int lit = headless().render(s).at(c.x, c.y).r;
  s.lightDirection = {0.0f, 0.0f, -1.0f};
  const int unlit = headless().render(s).at(c.x, c.y).r;
  EXPECT_GT(lit, unlit + 60);
  s.items[0].highlighted = true;
  EXPECT_GT(headless().render(s).at(c.x, c.y).g, unlit);  // highlight mixes towards pale yellow
}

TEST(HeadlessRender, GridIsDrawnOnTheGroundAndHiddenBehindObjects) {
  RenderScene s = boxScene({0.0f, 0.5f, -3.0f}, true);
  const Image im = headless().render(s);
  // The x = 0 grid line (a major line) at z = 2 lies in front of the camera, on open ground.
  const glm::ivec2 p = pixelOf(s.camera, {0.0f, 0.0f, 2.0f});
  bool dark = false;
  for (int dx = -1; dx <= 1; ++dx) {
    const auto q = im.at(p.x + dx, p.y);
    dark |= q.r + q.g + q.b < (0.2f + 0.4f + 0.6f) * 255.0f - 40.0f;
  }
  EXPECT_TRUE(dark);
  s.grid = false;
  EXPECT_TRUE(isBackground(headless().render(s).at(p.x, p.y), s.background));
}

TEST(HeadlessRender, LinesRespectDepthUnlessOnTop) {
  RenderScene s = boxScene({0.0f, 0.5f, 0.0f});
  // A vertical green line behind the box, through its middle.
  const Line behind{{0.0f, 0.1f, -1.0f}, {0.0f, 0.9f, -1.0f}, {0.0f, 1.0f, 0.0f}, false};
  s.lines.push_back(behind);
  const glm::ivec2 c = pixelOf(s.camera, {0.0f, 0.5f, -1.0f});
  auto greenNear = [&](const Image& im) {
    for (int dx = -1; dx <= 1; ++dx) {
      const auto q = im.at(c.x + dx, c.y);
      // Multisampling spreads a 1-pixel line over two pixels: look for green dominance.
      if (q.g > 100 && q.g > 2 * q.r) return true;
    }
    return false;
  };
  EXPECT_FALSE(greenNear(headless().render(s)));
  s.lines[0].onTop = true;
  EXPECT_TRUE(greenNear(headless().render(s)));
  // Switching the line's overlay kind off hides it; other kinds leave it alone.
  s.lines[0].kind = Overlay::Gaze;
  s.overlays = kAllOverlays & ~overlayBit(Overlay::Gaze);
  EXPECT_FALSE(greenNear(headless().render(s)));
  s.overlays = parseOverlays("gaze,path");
  EXPECT_TRUE(greenNear(headless().render(s)));
}

TEST(Overlays, ParseNamesAllAndNone) {
  EXPECT_EQ(parseOverlays("all"), kAllOverlays);
  EXPECT_EQ(parseOverlays("none"), 0u);
  EXPECT_EQ(parseOverlays("gaze,footfalls"), overlayBit(Overlay::Gaze) | overlayBit(Overlay::Footfalls));
  try {
    parseOverlays("gaze,paths");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'paths'"), std::string::npos) << e.what();
  }
}

TEST(HeadlessRender, SameSceneGivesIdenticalPixels) {
  const RenderScene s = boxScene({0.3f, 0.5f, 0.0f}, true);
  EXPECT_EQ(headless().render(s).rgba, headless().render(s).rgba);
}

TEST(HeadlessRender, MeshCacheFreesMeshesNoLongerReferenced) {
  HeadlessRenderer& h = headless();
  {
    RenderScene s = boxScene({0.0f, 0.5f, 0.0f});
    s.items.push_back({makeSphere(0.3f), glm::mat4(1.0f), {1, 1, 1}, false, 0});
    h.render(s);
    EXPECT_GE(h.renderer().cachedMeshCount(), 2u);
  }
  const size_t before = h.renderer().cachedMeshCount();
  RenderScene empty;
  h.render(empty);
  EXPECT_LT(h.renderer().cachedMeshCount(), before);
}

TEST(HeadlessRender, WithoutMultisamplingRegionsAreTheSame) {
  HeadlessRenderer plain(kW, kH, 0);
  EXPECT_EQ(plain.samples(), 0);
  const RenderScene s = boxScene({0.0f, 0.5f, 0.0f});
  const Image a = plain.render(s), b = headless().render(s);
  const glm::ivec2 c = pixelOf(s.camera, {0.0f, 0.5f, 0.5f});
  EXPECT_EQ(a.at(c.x, c.y), b.at(c.x, c.y));
  EXPECT_EQ(a.at(2, 2), b.at(2, 2));
}

TEST(HeadlessRender, RejectsSillySizes) {
  EXPECT_THROW(HeadlessRenderer(0, 10), Error);
  EXPECT_THROW(HeadlessRenderer(10, 100000), Error);
}

// ---- outputs

fs::path scratchDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("geppetto_render_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

void checkMp4(int w, int h, int expectW, int expectH) {
  if (!haveProgram("ffmpeg") || !haveProgram("ffprobe")) GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const fs::path dir = scratchDir("mp4");
  const std::string path = (dir / "ten.mp4").string();
  HeadlessRenderer r(w, h, 0);
  auto sink = openFrameSink(path, w, h, 30.0);
  for (int i = 0; i < 10; ++i) sink->write(r.render(boxScene({-1.0f + 0.2f * float(i), 0.5f, 0.0f})));
  sink->close();
  EXPECT_EQ(sink->framesWritten(), 10);
  const std::string probe = run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                "stream=nb_read_frames,width,height,codec_name,pix_fmt -of default=nw=1 '" +
                                path + "'");
  EXPECT_NE(probe.find("nb_read_frames=10"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=" + std::to_string(expectW) + "\n"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=" + std::to_string(expectH) + "\n"), std::string::npos) << probe;
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  fs::remove_all(dir);
}

TEST(FrameSink, Mp4HasTheFramesAndSizeWritten) { checkMp4(96, 64, 96, 64); }
TEST(FrameSink, OddSizedMp4IsPaddedToEven) { checkMp4(65, 49, 66, 50); }

TEST(FrameSink, PngDirectoryHoldsNumberedFramesWithThePicture) {
  const fs::path dir = scratchDir("png");
  const RenderScene s = boxScene({0.0f, 0.5f, 0.0f});
  const Image im = headless().render(s);
  auto sink = openFrameSink(dir.string() + "/", kW, kH, 30.0, 40);
  for (int i = 0; i < 3; ++i) sink->write(im);
  sink->close();
  EXPECT_TRUE(fs::exists(dir / "frame_00040.png"));
  EXPECT_TRUE(fs::exists(dir / "frame_00042.png"));
  EXPECT_FALSE(fs::exists(dir / "frame_00043.png"));
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load((dir / "frame_00041.png").c_str(), &w, &h, &n, 4);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(w, kW);
  EXPECT_EQ(h, kH);
  // Top row first in the file, as on screen: the box centre pixel is red in the file too.
  const glm::ivec2 c = pixelOf(s.camera, {0.0f, 0.5f, 0.5f});
  const unsigned char* q = px + (size_t(c.y) * kW + size_t(c.x)) * 4;
  EXPECT_TRUE(isRed({q[0], q[1], q[2], q[3]}));
  stbi_image_free(px);
  fs::remove_all(dir);
}

TEST(FrameSink, RefusesUnknownOutputsAndWrongFrameSizes) {
  EXPECT_THROW(openFrameSink("out.avi", 10, 10, 30), Error);
  EXPECT_THROW(openFrameSink("", 10, 10, 30), Error);
  const fs::path dir = scratchDir("wrong");
  auto sink = openFrameSink(dir.string() + "/", 10, 10, 30);
  Image small{5, 5, std::vector<uint8_t>(100, 0)};
  EXPECT_THROW(sink->write(small), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gp::render
