#pragma once
/// \file image.hpp
/// An 8-bit RGB image, PNG output (stb_image_write), blitting and bitmap text (stb_easy_font).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vfit::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major, top row first, 3 bytes per pixel
  Image() = default;
  Image(int w, int h, Rgb fill = {255, 255, 255});
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);
};

/// Atomically writes a PNG; throws IoError on failure.
void write_png(const std::filesystem::path& file, const Image& image);
/// Copies `src` into `dst` with its top-left corner at (x, y), clipped.
void blit(Image& dst, const Image& src, int x, int y);
/// Draws `text` with its top-left corner at (x, y); `scale` enlarges the 1-px strokes.
void draw_text(Image& dst, int x, int y, const std::string& text, Rgb color = {0, 0, 0}, int scale = 1);
/// Width in pixels of `text` at `scale`.
int text_width(const std::string& text, int scale = 1);

}  // namespace vfit::render
