#include "render/text.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>

#include "render/font.h"

namespace tsk::render {

namespace {

constexpr const char* kFont = "DejaVuSans";

int bitmap_scale(int size) { return std::max(1, size / 10); }  // the 8-pixel cell up to size 19

// Whether OIIO finds the font; asked once per process.
bool system_font_available() {
  static const bool ok = OIIO::ImageBufAlgo::text_size("Ag", 12, kFont).defined();
  return ok;
}

}  // namespace

int text_width(const std::string& text, const TextStyle& style) {
  if (!style.builtin && system_font_available()) {
    const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, style.size, kFont);
    if (r.defined()) return r.width();
  }
  return builtin_text_width(text, bitmap_scale(style.size));
}

int draw_text(Image& img, int x, int y, const std::string& text, const Rgb& color, const TextStyle& style) {
  if (!style.builtin && system_font_available()) {
    // Wrap our pixels (no copy); render_text composites the glyphs over them.
    OIIO::ImageBuf buf(OIIO::ImageSpec(img.width, img.height, 3, OIIO::TypeDesc::FLOAT), img.rgb.data());
    const float c[3] = {color[0], color[1], color[2]};
    if (OIIO::ImageBufAlgo::render_text(buf, x, y, text, style.size, kFont, c, OIIO::ImageBufAlgo::TextAlignX::Left,
                                        OIIO::ImageBufAlgo::TextAlignY::Top))
      return text_width(text, style);
  }
  const int s = bitmap_scale(style.size);
  draw_builtin_text(img, x, y, text, color, s);
  return builtin_text_width(text, s);
}

}  // namespace tsk::render
