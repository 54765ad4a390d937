// Labels: OpenImageIO's render_text with a system font when one is found (DejaVu Sans on Debian),
// else the built-in bitmap font. `builtin` forces the bitmap font (golden-image tests use it, so
// their pixels do not depend on FreeType or the installed fonts).
#pragma once
#include <string>

#include "render/image.h"

namespace tsk::render {

struct TextStyle {
  int size = 12;         // pixel height of a line (the bitmap font scales its 8-pixel cell by size / 10)
  bool builtin = false;  // force the bitmap font
};

// Draws `text` with its top-left corner at (x, y); returns its width in pixels.
int draw_text(Image& img, int x, int y, const std::string& text, const Rgb& color, const TextStyle& style);
int text_width(const std::string& text, const TextStyle& style);

}  // namespace tsk::render
