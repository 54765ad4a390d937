// Line plots of fitted blend polynomials over the per-example weights (eval --report's figure).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "render/image.h"
#include "render/text.h"

namespace tsk::render {

struct PlotCurve {
  std::string label;
  std::vector<double> coefficients;  // c_0..c_d of f(t) = Σ c_d t^d, drawn clamped to [0, 1] as at run time
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<std::pair<double, double>> points;  // the per-example weights
  std::vector<PlotCurve> curves;
};

// Draws one panel (axes over t ∈ [0, 1], y from the data and [0, 1]) into the w×h rectangle at (x, y).
void draw_plot_panel(Image& img, int x, int y, int w, int h, const PlotPanel& panel, const TextStyle& style);

}  // namespace tsk::render
