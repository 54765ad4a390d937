// A float RGB image (top-left origin, row-major) and the 2D drawing the preview sheets, colour bars
// and plots need. Written to disk with OpenImageIO: the format follows the extension (PNG, EXR, ...).
#pragma once
#include <array>
#include <string>
#include <vector>

namespace tsk::render {

using Rgb = std::array<float, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // 3 per pixel

  Image() = default;
  Image(int w, int h, Rgb fill = {1.f, 1.f, 1.f});
  float* at(int x, int y) { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
  const float* at(int x, int y) const { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  // Alpha-blends `c` into pixel (x, y); outside pixels are ignored.
  void blend(int x, int y, const Rgb& c, float alpha = 1.f);
};

void fill_rect(Image& img, int x0, int y0, int w, int h, const Rgb& c);
// A line of the given width (pixels), anti-aliased by coverage sampling.
void draw_line(Image& img, double x0, double y0, double x1, double y1, const Rgb& c, double width = 1.0);
// Copies `src` into `dst` with its top-left corner at (x, y), clipped.
void blit(Image& dst, const Image& src, int x, int y);

// Writes the image; PNG and other 8-bit formats are quantised with rounding, EXR keeps floats.
// Throws tsk::Error naming the file with OpenImageIO's reason.
void save_image(const Image& img, const std::string& path);

}  // namespace tsk::render
