#include "gui/render/image.h"

#include <stb_image_write.h>

#include "comms/error.h"

namespace gp::render {

void writePng(const std::string& path, const Image& im) {
  if (im.width <= 0 || im.height <= 0 || im.rgba.size() != size_t(im.width) * size_t(im.height) * 4)
    throw Error(path + ": cannot write an empty or malformed image");
  // Image rows are already top-down, so no vertical flip here.
  stbi_flip_vertically_on_write(0);
  if (!stbi_write_png(path.c_str(), im.width, im.height, 4, im.rgba.data(), im.width * 4))
    throw Error(path + ": cannot write the PNG (directory missing or not writable?)");
}

}  // namespace gp::render
