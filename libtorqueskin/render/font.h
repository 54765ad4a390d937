// The built-in bitmap font: 5×7 pixel glyphs on a 6×8 cell, times an integer scale.
#pragma once
#include <string>

#include "render/image.h"

namespace tsk::render {

// Draws `text` with its top-left corner at (x, y). Lower-case letters are drawn upper-case;
// characters without a glyph as '?'.
void draw_builtin_text(Image& img, int x, int y, const std::string& text, const Rgb& color, int scale = 1);
int builtin_text_width(const std::string& text, int scale = 1);
inline int builtin_text_height(int scale = 1) { return 7 * scale; }

}  // namespace tsk::render
