#include "render/image.h"

#include <torqueskin/types.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace tsk::render {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(3 * static_cast<size_t>(w) * h) {
  for (size_t i = 0; i < rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), rgb.begin() + i);
}

void Image::blend(int x, int y, const Rgb& c, float alpha) {
  if (!inside(x, y)) return;
  float* p = at(x, y);
  for (int k = 0; k < 3; ++k) p[k] = p[k] * (1.f - alpha) + c[k] * alpha;
}

void fill_rect(Image& img, int x0, int y0, int w, int h, const Rgb& c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x0 + w); ++x) std::copy(c.begin(), c.end(), img.at(x, y));
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, const Rgb& c, double width) {
  // Coverage of each pixel near the segment by 4×4 samples against the capsule of radius width/2.
  const double r = 0.5 * width;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - r - 1)), xb = static_cast<int>(std::ceil(std::max(x0, x1) + r + 1));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - r - 1)), yb = static_cast<int>(std::ceil(std::max(y0, y1) + r + 1));
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int y = std::max(0, ya); y <= std::min(img.height - 1, yb); ++y)
    for (int x = std::max(0, xa); x <= std::min(img.width - 1, xb); ++x) {
      int hits = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double px = x + (sx + 0.5) / 4.0, py = y + (sy + 0.5) / 4.0;
          const double t = len2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0, 1.0) : 0.0;
          const double ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
          if (ex * ex + ey * ey <= r * r) ++hits;
        }
      if (hits) img.blend(x, y, c, hits / 16.f);
    }
}

void blit(Image& dst, const Image& src, int x, int y) {
  for (int j = 0; j < src.height; ++j)
    for (int i = 0; i < src.width; ++i)
      if (dst.inside(x + i, y + j)) std::copy(src.at(i, j), src.at(i, j) + 3, dst.at(x + i, y + j));
}

void save_image(const Image& img, const std::string& path) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": OpenImageIO cannot write this format (" + OIIO::geterror() + "); use .png or .exr");
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  const bool is_float = ext == ".exr" || ext == ".EXR";
  OIIO::ImageSpec spec(img.width, img.height, 3, is_float ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec)) throw Error(path + ": cannot open for writing (" + out->geterror() + ")");
  bool ok;
  if (is_float) {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, img.rgb.data());
  } else {
    // Our own rounding, so the bytes do not depend on OIIO's float-to-8-bit conversion.
    std::vector<unsigned char> bytes(img.rgb.size());
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(std::lround(std::clamp(img.rgb[i], 0.f, 1.f) * 255.f));
    ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
  }
  if (!ok || !out->close()) throw Error(path + ": writing the image failed (" + out->geterror() + ")");
}

}  // namespace tsk::render
