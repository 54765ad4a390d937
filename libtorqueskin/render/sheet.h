// A sheet of labelled renders in a grid, every panel seen by one camera (so the panels compare),
// with an optional colour bar at the right and a caption line at the bottom: the layout of
// `torqueskin preview`'s torque sheets, per-channel heat maps and animation contact sheets.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/raycast.h"
#include "render/text.h"

namespace tsk::render {

// How the one camera looks at the panels: `fit` along the direction in which the meshes spread
// least (frame_meshes: a bent limb's plane); `front`, `back` and `side` a standing figure in glTF's
// frame (+Y up, the figure facing +Z): seen from +Z, from −Z, and its left side (from +X).
enum class SheetView { fit, front, back, side };

// The fixed views' camera directions (`fit` has none: false).
bool sheet_view_axes(SheetView view, std::array<double, 3>& forward, std::array<double, 3>& up);

struct SheetPanel {
  const RenderMesh* mesh = nullptr;  // coloured already
  std::vector<std::string> label;    // lines above the render
  bool own_view = false;             // seen by `view`'s camera instead of the sheet's (one camera per view, framing every panel)
  SheetView view = SheetView::fit;
};

struct ColorBar {
  double lo = 0.0, hi = 1.0;
  std::string label;
};

struct SheetOptions {
  int width = 0, height = 0;  // the whole sheet
  int columns = 1;            // panels per row; rows follow from the panel count
  SheetView view = SheetView::fit;
  bool color_bar = false;  // a heat_color bar at the right, `bar_width` pixels wide
  int bar_width = 110;
  ColorBar bar;
  std::string caption;  // the bottom line
  TextStyle style;
};

// The label band above each panel holds the most lines any panel has. Throws tsk::Error when the
// sheet is too small for its panels (no pixels left to render into).
Image draw_sheet(const std::vector<SheetPanel>& panels, const SheetOptions& options);

}  // namespace tsk::render
