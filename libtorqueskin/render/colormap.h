// Colour maps for error heat maps and displacement tints, and the colour bar that explains them.
#pragma once
#include <string>

#include "render/image.h"
#include "render/text.h"

namespace tsk::render {

// Perceptually ordered dark-to-bright map (viridis, piecewise linear through 9 samples); t in [0, 1].
Rgb heat_color(double t);

// A vertical colour bar in the w×h rectangle at (x, y), `lo` at the bottom and `hi` at the top,
// with tick labels to its right and `label` above it.
void draw_color_bar(Image& img, int x, int y, int w, int h, double lo, double hi, const std::string& label, const TextStyle& style);

// Short number for labels ("0", "1.5e-07", "12.3").
std::string short_number(double v);

}  // namespace tsk::render
