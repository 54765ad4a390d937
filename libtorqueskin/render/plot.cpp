#include "render/plot.h"

#include <algorithm>
#include <cmath>

#include "render/colormap.h"

namespace tsk::render {

namespace {

double horner_clamped(const std::vector<double>& c, double t) {
  double v = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) v = v * t + *it;
  return std::clamp(v, 0.0, 1.0);
}

const Rgb kCurveColors[] = {{0.85f, 0.37f, 0.01f}, {0.46f, 0.44f, 0.70f}, {0.11f, 0.62f, 0.47f}, {0.91f, 0.16f, 0.54f}};

}  // namespace

void draw_plot_panel(Image& img, int x, int y, int w, int h, const PlotPanel& p, const TextStyle& style) {
  const Rgb black{0.f, 0.f, 0.f}, grey{0.85f, 0.85f, 0.85f};
  double ylo = 0.0, yhi = 1.0;
  for (const auto& [t, v] : p.points) ylo = std::min(ylo, v), yhi = std::max(yhi, v);
  const double pad = 0.05 * (yhi - ylo);
  ylo -= pad, yhi += pad;
  const int left = x + text_width("-0.00", style) + 10, right = x + w - 8;
  const int top = y + style.size + 8, bottom = y + h - 2 * style.size - 18;
  auto X = [&](double t) { return left + t * (right - left); };
  auto Y = [&](double v) { return bottom - (v - ylo) / (yhi - ylo) * (bottom - top); };
  draw_text(img, x + (w - text_width(p.title, style)) / 2, y + 2, p.title, black, style);
  for (int k = 0; k <= 4; ++k) {  // grid and ticks
    const double t = k / 4.0, v = ylo + (yhi - ylo) * k / 4.0;
    draw_line(img, X(t), top, X(t), bottom, grey);
    draw_line(img, left, Y(v), right, Y(v), grey);
    const std::string tl = short_number(t), vl = short_number(std::round(v * 100) / 100);
    draw_text(img, static_cast<int>(X(t)) - text_width(tl, style) / 2, bottom + 4, tl, black, style);
    draw_text(img, left - 6 - text_width(vl, style), static_cast<int>(Y(v)) - style.size / 2, vl, black, style);
  }
  draw_line(img, left, bottom, right, bottom, black);
  draw_line(img, left, top, left, bottom, black);
  draw_text(img, x + (w - text_width(p.x_label, style)) / 2, bottom + style.size + 8, p.x_label, black, style);
  draw_text(img, x + 2, y + 2, p.y_label, black, style);
  for (size_t c = 0; c < p.curves.size(); ++c) {
    const Rgb col = kCurveColors[c % 4];
    const int steps = 100;
    for (int s = 0; s < steps; ++s) {
      const double t0 = s / double(steps), t1 = (s + 1) / double(steps);
      draw_line(img, X(t0), Y(horner_clamped(p.curves[c].coefficients, t0)), X(t1), Y(horner_clamped(p.curves[c].coefficients, t1)), col,
                2.0);
    }
    // Legend, top right.
    const int ly = top + 4 + static_cast<int>(c) * (style.size + 4);
    const int lx = right - text_width(p.curves[c].label, style) - 24;
    draw_line(img, lx, ly + style.size / 2.0, lx + 16, ly + style.size / 2.0, col, 2.0);
    draw_text(img, lx + 20, ly, p.curves[c].label, black, style);
  }
  for (const auto& [t, v] : p.points) fill_rect(img, static_cast<int>(X(t)) - 2, static_cast<int>(Y(v)) - 2, 5, 5, black);
}

}  // namespace tsk::render
