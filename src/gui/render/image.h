#pragma once
// An 8-bit RGBA picture, top row first (as files, video frames and screen coordinates are).
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace gp::render {

struct Image {
  int width = 0, height = 0;   // pixels
  std::vector<uint8_t> rgba;   // width * height * 4, row 0 = top
  glm::u8vec4 at(int x, int y) const {
    const size_t i = (size_t(y) * size_t(width) + size_t(x)) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

// Writes a PNG; throws gp::Error naming the path if it cannot.
void writePng(const std::string& path, const Image& image);

}  // namespace gp::render
