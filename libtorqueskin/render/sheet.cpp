#include "render/sheet.h"

#include <torqueskin/types.h>

#include <algorithm>

#include "render/colormap.h"

namespace tsk::render {

namespace {

const Rgb kBlack{0.f, 0.f, 0.f}, kSeparator{0.6f, 0.6f, 0.6f};

Camera camera_for(const std::vector<const RenderMesh*>& meshes, double aspect, SheetView view) {
  std::array<double, 3> forward, up;
  return sheet_view_axes(view, forward, up) ? frame_meshes_facing(meshes, aspect, forward, up) : frame_meshes(meshes, aspect);
}

}  // namespace

bool sheet_view_axes(SheetView view, std::array<double, 3>& forward, std::array<double, 3>& up) {
  up = {0, 1, 0};
  switch (view) {
    case SheetView::front: forward = {0, 0, -1}; return true;
    case SheetView::back: forward = {0, 0, 1}; return true;
    case SheetView::side: forward = {-1, 0, 0}; return true;
    case SheetView::fit: break;
  }
  return false;
}

Image draw_sheet(const std::vector<SheetPanel>& panels, const SheetOptions& o) {
  const int n = static_cast<int>(panels.size());
  if (!n) throw Error("a sheet needs at least one panel");
  const int columns = std::clamp(o.columns, 1, n), rows = (n + columns - 1) / columns;
  const int W = o.width, H = o.height, bar = o.color_bar ? o.bar_width : 0;
  const int line = o.style.size + 4;
  size_t lines = 1;
  for (const SheetPanel& p : panels) lines = std::max(lines, p.label.size());
  // One label line gives the band of the one-channel sheets (size + 6), whose pixels must not change.
  const int top = static_cast<int>(lines) * line + 2, bottom = o.style.size + 6;
  const int pw = (W - bar) / columns, cell = (H - bottom) / rows;
  if (pw < 1 || cell - top < 1)
    throw FileError("a " + std::to_string(W) + "x" + std::to_string(H) + " sheet has no room for " + std::to_string(n) + " panels of " +
                    std::to_string(lines) + " label lines: give a larger --width / --height");
  std::vector<const RenderMesh*> all;
  for (const SheetPanel& p : panels) all.push_back(p.mesh);
  const double aspect = double(pw) / (cell - top);
  const Camera cam = camera_for(all, aspect, o.view);
  Image img(W, H);
  for (int k = 0; k < n; ++k) {
    const int col = k % columns, row = k / columns, x = col * pw, y = row * cell;
    const bool other = panels[k].own_view && panels[k].view != o.view;
    render_mesh(*panels[k].mesh, other ? camera_for(all, aspect, panels[k].view) : cam, img, x, y + top, pw, cell - top);
    for (size_t i = 0; i < panels[k].label.size(); ++i)
      draw_text(img, x + 4, y + 2 + static_cast<int>(i) * line, panels[k].label[i], kBlack, o.style);
    // The last row's separators run through the caption band, as the one-row sheets always drew them.
    if (col) fill_rect(img, x, y, 1, row == rows - 1 ? H - y : cell, kSeparator);
    if (row && !col) fill_rect(img, 0, y, columns * pw, 1, kSeparator);
  }
  if (bar) draw_color_bar(img, W - bar + 6, 2, 14, H - 4, o.bar.lo, o.bar.hi, o.bar.label, o.style);
  draw_text(img, 4, H - bottom + 3, o.caption, kBlack, o.style);
  return img;
}

}  // namespace tsk::render
