#include "render/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tsk::render {

Rgb heat_color(double t) {
  static const float kViridis[9][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                                       {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                                       {0.135f, 0.659f, 0.518f}, {0.478f, 0.821f, 0.318f}, {0.993f, 0.906f, 0.144f}};
  if (!std::isfinite(t)) t = 0.0;
  const double s = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(s));
  const float f = static_cast<float>(s - i);
  return {kViridis[i][0] + f * (kViridis[i + 1][0] - kViridis[i][0]), kViridis[i][1] + f * (kViridis[i + 1][1] - kViridis[i][1]),
          kViridis[i][2] + f * (kViridis[i + 1][2] - kViridis[i][2])};
}

std::string short_number(double v) {
  char buf[32];
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  std::snprintf(buf, sizeof buf, a >= 1e-2 && a < 1e4 ? "%.3g" : "%.2e", v);
  return buf;
}

void draw_color_bar(Image& img, int x, int y, int w, int h, double lo, double hi, const std::string& label, const TextStyle& style) {
  const int top = y + 2 * style.size + 4;  // room for the label and the top tick label
  const int bar_h = std::max(1, h - (top - y) - style.size / 2);
  draw_text(img, x, y, label, {0.f, 0.f, 0.f}, style);
  for (int j = 0; j < bar_h; ++j) fill_rect(img, x, top + j, w, 1, heat_color(1.0 - (j + 0.5) / bar_h));
  const int ticks = 4;
  for (int k = 0; k <= ticks; ++k) {
    const int ty = top + (bar_h - 1) * (ticks - k) / ticks;
    fill_rect(img, x + w, ty, 3, 1, {0.f, 0.f, 0.f});
    draw_text(img, x + w + 5, std::max(0, ty - style.size / 2), short_number(lo + (hi - lo) * k / ticks), {0.f, 0.f, 0.f}, style);
  }
}

}  // namespace tsk::render
