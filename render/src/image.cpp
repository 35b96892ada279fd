#include "vfit/render/image.hpp"

#include "vfit/core/atomic_file.hpp"
#include "vfit/core/error.hpp"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <stb/stb_easy_font.h>

#include <algorithm>

namespace vfit::render {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3) {
  for (size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Rgb Image::at(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const size_t i = (static_cast<size_t>(y) * width + x) * 3;
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

void write_png(const std::filesystem::path& file, const Image& image) {
  atomic_write(file, [&](const std::filesystem::path& tmp) {
    if (!stbi_write_png(tmp.string().c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3))
      throw IoError(file, "cannot write PNG");
  });
}

void blit(Image& dst, const Image& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x) dst.set(x0 + x, y0 + y, src.at(x, y));
}

void draw_text(Image& dst, int x0, int y0, const std::string& text, Rgb color, int scale) {
  // stb_easy_font emits axis-aligned quads (4 vertices of 16 bytes: x, y, z, colour).
  static thread_local std::vector<char> buffer(1 << 16);
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    const float* v = reinterpret_cast<const float*>(buffer.data() + q * 64);
    const float xa = std::min(v[0], v[8]), xb = std::max(v[0], v[8]);
    const float ya = std::min(v[1], v[9]), yb = std::max(v[1], v[9]);
    for (int y = static_cast<int>(ya * scale); y < static_cast<int>(yb * scale); ++y)
      for (int x = static_cast<int>(xa * scale); x < static_cast<int>(xb * scale); ++x) dst.set(x0 + x, y0 + y, color);
  }
}

int text_width(const std::string& text, int scale) {
  return stb_easy_font_width(const_cast<char*>(text.c_str())) * scale;
}

}  // namespace vfit::render
