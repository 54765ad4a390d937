// torqueskin-preview (run as `torqueskin preview`): ray-cast renders of a fitted asset at several
// torques side by side, tinted by how far each panel moved from the first torque's shape (the
// analog of the paper's Figs. 7–8; for a several-channel model: every channel at its minimum, at its
// maximum, one side loaded); with --channel-heat, each channel's reach as a heat map; with
// --error-against, the per-vertex squared error against an example as a heat map with a colour bar.
// `--job FILE` draws the images of `eval --report`.
// A separate executable: it links Embree and OpenImageIO, which the other commands must not load.
#include <CLI/CLI.hpp>
#include <render/colormap.h>  // torqueskin_render's public headers
#include <render/image.h>
#include <render/plot.h>
#include <render/raycast.h>
#include <render/sheet.h>
#include <render/text.h>
#include <torqueskin/animation.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/examples.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/pose.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <limits>
#include <sstream>

#include "exit_status.h"
#include "preview_frames.h"
#include "preview_torque_panels.h"

namespace {

using namespace tsk;
using namespace tsk::render;

// OpenImageIO writes to a file name, so the image goes to a registered temporary beside the output
// (the extension kept: it picks the format) and is published only when complete (a full disk leaves
// no truncated image and exits 2).
void save_image_safely(const Image& img, const std::string& path) {
  tsk::check_output_against_inputs(path);
  const std::string temp = tsk::make_temp_file_path(path);
  try {
    save_image(img, temp);
  } catch (const std::exception& e) {
    tsk::discard_temp_file(temp);
    throw tsk::FileError(path + ": cannot write the image (" + std::string(e.what()) + "); free some space or choose another folder");
  }
  tsk::publish_temp_file(temp, path);
}

struct Options {
  std::string model, pose, error_against, output, job, view;
  std::string animation, frames;     // --animation CLIP [--frames A:B:STEP]: a contact sheet
  std::vector<std::string> torques;  // --torques, each occurrence (preview_torque_panels.h)
  bool channel_heat = false;
  int width = 0, height = 0;   // the sheet; 0 = default
  double tint_scale_mm = 0.0;  // displacement shown at full tint; 0 = the sheet's largest
  bool builtin_font = false, quiet = false;
};

const Rgb kBlack{0.f, 0.f, 0.f};

// Embree aborts on a non-finite or huge vertex and reads out of bounds on a bad index: every mesh is
// checked before it is rendered. 1e6 m bounds any limb; beyond it the camera's arithmetic breaks down.
constexpr double kMaxCoordinate = 1e6;
constexpr size_t kMaxPanels = tsk::cli::kMaxPreviewPanels;

void check_render_mesh(const RenderMesh& m, const std::string& what) {
  if (m.positions.size() % 3 != 0 || m.triangles.size() % 3 != 0)
    throw Error(what + ": positions and triangles need 3 values per vertex / triangle");
  const size_t vertices = m.positions.size() / 3;
  if (!m.colors.empty() && m.colors.size() != m.positions.size())
    throw Error(what + ": " + std::to_string(m.colors.size() / 3) + " colours for " + std::to_string(vertices) + " vertices");
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!std::isfinite(m.positions[i]) || std::abs(m.positions[i]) > kMaxCoordinate)
      throw Error(what + ": vertex " + std::to_string(i / 3) + " is at a position that is " +
                  (std::isfinite(m.positions[i]) ? "beyond 1e6 m" : "not a finite number") +
                  "; nothing was rendered (check the model and the pose with `torqueskin lint` and `torqueskin pose`)");
  for (size_t t = 0; t < m.triangles.size(); ++t)
    if (m.triangles[t] >= vertices)
      throw Error(what + ": triangle " + std::to_string(t / 3) + " names vertex " + std::to_string(m.triangles[t]) + " of " +
                  std::to_string(vertices));
}

RenderMesh mesh_of(const std::vector<float>& positions, const MeshGeometry& g) {
  RenderMesh m;
  m.positions = positions;
  for (const auto& t : g.triangles) m.triangles.insert(m.triangles.end(), t.begin(), t.end());
  return m;
}

// The example's shape per glTF vertex (world space), its pose, and its torque from asset.extras when present.
ExampleShape example_shape(const std::string& path, const FittedAsset& asset, std::vector<float>& positions, double* torque) {
  ExampleShape ex = load_example_shape(path, asset.skeleton, asset.skeleton.name[asset.model.mesh_node], asset.geometry);
  for (const Vec3& p : ex.positions)
    for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(p[c]));
  if (ex.torque) *torque = *ex.torque;
  return ex;
}

// The torques of a panel for messages: "torque 60 N*m" (one channel), "elbow=25, shoulder=7" (several).
std::string torques_text(const FittedAsset& asset, const std::vector<double>& torques) {
  if (!asset.model.several_channels()) return tsk::cli::torque_label(torques[0], asset.model.torque_unit);
  std::string out;
  for (size_t k = 0; k < torques.size(); ++k)
    out += (k ? ", " : "") + tsk::cli::channel_joint_name(asset.model, asset.skeleton, k) + "=" + tsk::cli::readable_number(torques[k]);
  return out;
}

// The model evaluated at one torque per channel, checked for rendering (`what` names the pose).
RenderMesh posed_mesh(Evaluator& ev, const FittedAsset& asset, const std::vector<Mat4>& local, const std::vector<double>& torques,
                      const std::string& what) {
  std::vector<float> pos(3 * asset.geometry.vertex_count());
  ev.evaluate(local.data(), torques.data(), torques.size(), pos.data(), nullptr);
  RenderMesh m = mesh_of(pos, asset.geometry);
  check_render_mesh(m, asset.file + " posed by " + what + " at " + torques_text(asset, torques));
  return m;
}

// Per vertex: how far `m` moved from `reference` (same vertices).
std::vector<double> displacement(const RenderMesh& m, const RenderMesh& reference) {
  std::vector<double> d(m.positions.size() / 3);
  for (size_t v = 0; v < d.size(); ++v) {
    double s = 0.0;
    for (int c = 0; c < 3; ++c) s += std::pow(double(m.positions[3 * v + c]) - reference.positions[3 * v + c], 2);
    d[v] = std::sqrt(s);
  }
  return d;
}

// Grey to warm by displacement, `full` (m) at full tint; 0 = no tint.
void tint(RenderMesh& m, const std::vector<double>& disp, double full) {
  const Rgb base{0.78f, 0.78f, 0.78f}, warm{0.95f, 0.33f, 0.08f};
  for (double d : disp) {
    const float t = full > 0 ? static_cast<float>(std::min(1.0, d / full)) : 0.f;
    for (int c = 0; c < 3; ++c) m.colors.push_back(base[c] + t * (warm[c] - base[c]));
  }
}

SheetView sheet_view(const Options& o, const FittedAsset& asset) {
  if (o.view == "front") return SheetView::front;
  if (o.view == "side") return SheetView::side;
  if (o.view == "back") return SheetView::back;
  if (o.view == "fit") return SheetView::fit;
  // A several-channel model is a figure (a body): seen from the front, standing.
  return asset.model.several_channels() ? SheetView::front : SheetView::fit;
}

// The sheet's size: --width / --height, else `panel_width` per column and a height for the view.
SheetOptions sheet_options(const Options& o, SheetView view, int columns, int rows, int extra_width = 0) {
  SheetOptions s;
  s.view = view;
  s.columns = columns;
  s.width = o.width ? o.width : 256 * columns + extra_width;
  s.height = o.height ? o.height : (view == SheetView::fit ? 320 : 480) * rows;
  s.style = TextStyle{12, o.builtin_font};
  return s;
}

// --error-against: the squared error per vertex against an example, as a heat map with a colour bar.
void error_map(const Options& o, const FittedAsset& asset, Evaluator& ev, std::vector<Mat4> local, std::vector<std::string>& warnings) {
  const TextStyle style{12, o.builtin_font};
  double torque = std::numeric_limits<double>::quiet_NaN();
  std::vector<float> target;
  const ExampleShape ex = example_shape(o.error_against, asset, target, &torque);
  std::vector<double> torques;
  std::vector<std::string> label;
  if (!asset.model.several_channels()) {
    if (!o.torques.empty()) torque = tsk::cli::torque_panels(o.torques, asset.model, asset.skeleton, warnings).front().torques[0];
    if (std::isnan(torque)) throw Error(o.error_against + ": has no asset.extras.torque; give the example's torque with --torques T");
    torques = {torque};
    label = {tsk::cli::torque_label(torque, asset.model.torque_unit) + " vs example"};
  } else {
    // An example of a several-channel model names one torque per channel: given on the command line.
    if (o.torques.empty())
      throw Error(o.error_against + ": the model has " + std::to_string(asset.model.channel_count()) +
                  " torque channels; give the example's torques as one panel, --torques JOINT=VALUE[,JOINT=VALUE...]");
    const auto panels = tsk::cli::torque_panels(o.torques, asset.model, asset.skeleton, warnings);
    if (panels.size() != 1)
      throw FileError("--torques: " + std::to_string(panels.size()) + " panels; --error-against compares one setting: give one");
    torques = panels[0].torques;
    label = {"vs example"};
    for (const std::string& l : panels[0].label) label.push_back(l);
  }
  if (o.pose.empty()) {
    local = ex.local;
    warnings.insert(warnings.end(), ex.pose_warnings.begin(), ex.pose_warnings.end());
  }
  RenderMesh m = posed_mesh(ev, asset, local, torques, o.pose.empty() ? o.error_against : o.pose);
  std::vector<double> err(asset.geometry.vertex_count());
  double hi = 0.0;
  for (size_t v = 0; v < err.size(); ++v) {
    double s = 0.0;
    for (int c = 0; c < 3; ++c)
      s += (double(m.positions[3 * v + c]) - target[3 * v + c]) * (double(m.positions[3 * v + c]) - target[3 * v + c]);
    err[v] = s;
    hi = std::max(hi, s);
  }
  for (double e : err) {
    const Rgb c = heat_color(hi > 0 ? e / hi : 0.0);
    m.colors.insert(m.colors.end(), c.begin(), c.end());
  }
  const int W = o.width ? o.width : 420, H = o.height ? o.height : 320, bar = std::min(110, W / 3);
  Image img(W, H);
  const int top = static_cast<int>(label.size()) * (style.size + 4) + 2;
  if (H - top < 1)
    throw FileError("a " + std::to_string(W) + "x" + std::to_string(H) + " image has no room for its labels: give a larger --height");
  const double aspect = double(W - bar) / (H - top);
  const SheetView view = sheet_view(o, asset);
  std::array<double, 3> forward, up;
  const Camera cam = sheet_view_axes(view, forward, up) ? frame_meshes_facing({&m}, aspect, forward, up) : frame_meshes({&m}, aspect);
  render_mesh(m, cam, img, 0, top, W - bar, H - top);
  for (size_t i = 0; i < label.size(); ++i) draw_text(img, 4, 2 + static_cast<int>(i) * (style.size + 4), label[i], kBlack, style);
  draw_color_bar(img, W - bar + 6, 2, 14, H - 4, 0.0, hi, "sq. err. m^2", style);
  save_image_safely(img, o.output);
}

// The torque sheet: one panel per torque setting, tinted by how far it moved from the first panel.
void torque_sheet(const Options& o, const FittedAsset& asset, Evaluator& ev, const std::vector<Mat4>& local,
                  std::vector<std::string>& warnings) {
  const std::vector<tsk::cli::TorquePanel> panels = tsk::cli::torque_panels(o.torques, asset.model, asset.skeleton, warnings);
  std::vector<RenderMesh> meshes;
  for (const auto& p : panels) meshes.push_back(posed_mesh(ev, asset, local, p.torques, o.pose.empty() ? "its rest pose" : o.pose));
  // Tint: displacement from the first panel's shape, one scale for the sheet.
  double dmax = 0.0;
  std::vector<std::vector<double>> disp;
  for (const RenderMesh& m : meshes) {
    disp.push_back(displacement(m, meshes[0]));
    for (double d : disp.back()) dmax = std::max(dmax, d);
  }
  const double full = o.tint_scale_mm > 0 ? 1e-3 * o.tint_scale_mm : dmax;
  for (size_t k = 0; k < meshes.size(); ++k) tint(meshes[k], disp[k], full);
  const int n = static_cast<int>(meshes.size());
  SheetOptions s = sheet_options(o, sheet_view(o, asset), n, 1);
  char buf[96];
  std::snprintf(buf, sizeof buf, "tint: moved vs first, max %.2f mm", 1000.0 * dmax);  // (keeps its meaning with --tint-scale)
  s.caption = buf;
  std::vector<SheetPanel> sheet;
  for (int k = 0; k < n; ++k) sheet.push_back({&meshes[k], panels[k].label});
  save_image_safely(draw_sheet(sheet, s), o.output);
}

// --channel-heat: one panel per channel at its maximum (the others at their minimum), coloured by how
// far it moved from every channel at its minimum, on one scale for the sheet: where each channel acts.
void channel_heat_sheet(const Options& o, const FittedAsset& asset, Evaluator& ev, const std::vector<Mat4>& local) {
  const TorqueModel& model = asset.model;
  const std::string what = o.pose.empty() ? "its rest pose" : o.pose;
  const std::vector<double> lows = torques_at(model, 0.0), highs = torques_at(model, 1.0);
  const RenderMesh reference = posed_mesh(ev, asset, local, lows, what);
  std::vector<RenderMesh> meshes;
  std::vector<std::vector<double>> disp;
  std::vector<double> peak;
  double dmax = 0.0;
  for (size_t k = 0; k < model.channel_count(); ++k) {
    std::vector<double> t = lows;
    t[k] = highs[k];
    meshes.push_back(posed_mesh(ev, asset, local, t, what));
    disp.push_back(displacement(meshes.back(), reference));
    peak.push_back(*std::max_element(disp.back().begin(), disp.back().end()));
    dmax = std::max(dmax, peak.back());
  }
  // Each panel on its own peak, so a small channel's reach shows beside a large one's (the peaks are
  // in the labels); --tint-scale puts every panel on one scale in millimetres.
  const bool one_scale = o.tint_scale_mm > 0;
  for (size_t k = 0; k < meshes.size(); ++k) {
    const double full = one_scale ? 1e-3 * o.tint_scale_mm : peak[k];
    for (double d : disp[k]) {
      const Rgb c = heat_color(full > 0 ? d / full : 0.0);
      meshes[k].colors.insert(meshes[k].colors.end(), c.begin(), c.end());
    }
  }
  // A figure seen from the front or the back gets both rows: a muscle's bulge may face either way.
  const SheetView view = sheet_view(o, asset);
  const bool both = view == SheetView::front || view == SheetView::back;
  const int n = static_cast<int>(meshes.size()), bar = 110;
  SheetOptions s = sheet_options(o, view, n, both ? 2 : 1, bar);
  s.color_bar = true;
  s.bar_width = std::min(bar, s.width / 3);
  s.bar = one_scale ? ColorBar{0.0, o.tint_scale_mm, "moved, mm"} : ColorBar{0.0, 1.0, "of its peak"};
  char caption[128];
  std::snprintf(caption, sizeof caption, "heat: each channel at its maximum vs all at minimum; largest peak %.2f mm", 1000.0 * dmax);
  s.caption = caption;
  std::vector<SheetPanel> sheet;
  for (size_t k = 0; k < meshes.size(); ++k) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "peak %.2f mm", 1000.0 * peak[k]);
    const std::string unit = model.several_channels() ? model.channels[k].unit : model.torque_unit;
    sheet.push_back(
        {&meshes[k],
         {tsk::cli::channel_joint_name(model, asset.skeleton, k), "at " + tsk::cli::readable_number(highs[k]) + " " + unit, buf}});
  }
  if (both) {
    const SheetView opposite = view == SheetView::front ? SheetView::back : SheetView::front;
    for (size_t k = 0; k < meshes.size(); ++k)
      sheet.push_back(
          {&meshes[k],
           {tsk::cli::channel_joint_name(model, asset.skeleton, k), opposite == SheetView::back ? "from behind" : "from the front"},
           true,
           opposite});
  }
  save_image_safely(draw_sheet(sheet, s), o.output);
}

// A contact-sheet panel's label: its time and the torques the clip gives there.
std::vector<std::string> clip_panel_label(const FittedAsset& asset, double time, const ClipSample& s) {
  std::vector<std::string> label{"t = " + tsk::cli::readable_number(time) + " s"};
  bool animated = false;
  for (bool a : s.torque_animated) animated = animated || a;
  const TorqueModel& m = asset.model;
  if (!m.several_channels()) {
    label.push_back(tsk::cli::torque_label(s.torques[0], m.torque_unit, 3));
  } else {
    const std::vector<std::string> loaded = tsk::cli::loaded_channel_lines(m, asset.skeleton, s.torques, 6, 3);
    if (loaded.empty()) label.push_back("all at minimum");
    label.insert(label.end(), loaded.begin(), loaded.end());
  }
  if (!animated) label.push_back("(torque not animated)");
  return label;
}

// --animation: a contact sheet of a clip, one panel per sampled time (row by row), each posed and
// torqued as the clip gives it, tinted by how far the torque moved it from the same pose at every
// channel's minimum (the muscle, not the motion), one scale for the sheet.
void clip_sheet(const Options& o, const FittedAsset& asset, Evaluator& ev) {
  const size_t clip = find_clip(asset, o.animation);
  ClipInfo info;
  for (const ClipInfo& c : list_clips(asset))
    if (c.index == clip) info = c;
  const std::string name = info.name.empty() ? std::to_string(clip) : info.name;
  const std::vector<double> times = tsk::cli::contact_sheet_times(o.frames, name, info.start, info.end);
  const std::vector<double> lows = torques_at(asset.model, 0.0);
  std::vector<RenderMesh> meshes;
  std::vector<std::vector<double>> disp;
  std::vector<std::vector<std::string>> labels;
  double dmax = 0.0;
  for (double t : times) {
    const ClipSample s = sample_clip(asset, clip, t);
    const std::string what = "clip '" + name + "' at " + tsk::cli::readable_number(t) + " s";
    meshes.push_back(posed_mesh(ev, asset, s.locals, s.torques, what));
    disp.push_back(displacement(meshes.back(), posed_mesh(ev, asset, s.locals, lows, what)));
    for (double d : disp.back()) dmax = std::max(dmax, d);
    labels.push_back(clip_panel_label(asset, t, s));
  }
  const double full = o.tint_scale_mm > 0 ? 1e-3 * o.tint_scale_mm : dmax;
  for (size_t k = 0; k < meshes.size(); ++k) tint(meshes[k], disp[k], full);
  const int n = static_cast<int>(meshes.size()), columns = std::min(n, tsk::cli::kContactColumns);
  SheetOptions s = sheet_options(o, sheet_view(o, asset), columns, (n + columns - 1) / columns);
  char buf[128];
  std::snprintf(buf, sizeof buf, "clip '%s'; tint: moved by the torque vs the same pose at minimum, max %.2f mm", name.c_str(),
                1000.0 * dmax);
  s.caption = buf;
  std::vector<SheetPanel> sheet;
  for (int k = 0; k < n; ++k) sheet.push_back({&meshes[k], labels[k]});
  save_image_safely(draw_sheet(sheet, s), o.output);
}

int preview(const Options& o) {
  const FittedAsset asset = load_fitted_asset(o.model);
  std::vector<std::string> warnings = asset.warnings;
  Evaluator ev(asset.model, asset.geometry, asset.skeleton);
  std::vector<Mat4> local = asset.skeleton.rest_local;
  if (!o.pose.empty()) local = load_pose(o.pose, asset.skeleton, &warnings);
  if (!o.animation.empty())
    clip_sheet(o, asset, ev);
  else if (!o.error_against.empty())
    error_map(o, asset, ev, local, warnings);
  else if (o.channel_heat)
    channel_heat_sheet(o, asset, ev, local);
  else
    torque_sheet(o, asset, ev, local, warnings);
  if (!o.quiet)
    for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return 0;
}

// A job's number, refused unless finite.
double finite_number(const nlohmann::json& value, const std::string& what) {
  const double v = value.get<double>();
  if (!std::isfinite(v)) throw Error(what + ": is not a finite number");
  return v;
}

// The images of a parsed job; its sizes, indices and numbers are checked before use (it is input).
int render_job(const Options& o, const nlohmann::json& job) {
  const TextStyle style{13, o.builtin_font};
  size_t heatmap = 0;
  for (const auto& h : job.value("heatmaps", nlohmann::json::array())) {
    const std::string where = o.job + ": /heatmaps/" + std::to_string(heatmap++);
    RenderMesh m;
    m.positions = h.at("positions").get<std::vector<float>>();
    m.triangles = h.at("triangles").get<std::vector<uint32_t>>();
    check_render_mesh(m, where);
    const std::vector<double> values = h.at("values").get<std::vector<double>>();
    if (values.size() != m.positions.size() / 3)
      throw Error(where + "/values: " + std::to_string(values.size()) + " values for " + std::to_string(m.positions.size() / 3) +
                  " vertices");
    for (size_t v = 0; v < values.size(); ++v) finite_number(values[v], where + "/values/" + std::to_string(v));
    if (h.at("range").size() != 2) throw Error(where + "/range: needs [low, high]");
    const double lo = finite_number(h.at("range")[0], where + "/range/0"), hi = finite_number(h.at("range")[1], where + "/range/1");
    for (double v : values) {
      const Rgb c = heat_color(hi > lo ? (v - lo) / (hi - lo) : 0.0);
      m.colors.insert(m.colors.end(), c.begin(), c.end());
    }
    const int W = 460, H = 360, bar = 120, top = style.size + 8;
    Image img(W, H);
    render_mesh(m, frame_meshes({&m}, double(W - bar) / (H - top)), img, 0, top, W - bar, H - top);
    draw_text(img, 4, 3, h.value("title", ""), kBlack, style);
    draw_color_bar(img, W - bar + 8, 3, 16, H - 6, lo, hi, h.value("value_label", ""), style);
    save_image_safely(img, h.at("output").get<std::string>());
  }
  size_t plot = 0;
  for (const auto& p : job.value("plots", nlohmann::json::array())) {
    const std::string where = o.job + ": /plots/" + std::to_string(plot++);
    const auto& panels = p.at("panels");
    if (!panels.is_array() || panels.empty() || panels.size() > kMaxPanels)
      throw Error(where + "/panels: needs 1 to " + std::to_string(kMaxPanels) + " panels");
    const int pw = 440, H = 330;
    Image img(pw * static_cast<int>(panels.size()), H);
    int k = 0;
    for (const auto& jp : panels) {
      PlotPanel panel;
      panel.title = jp.value("title", "");
      panel.x_label = jp.value("x_label", "");
      panel.y_label = jp.value("y_label", "");
      for (const auto& pt : jp.at("points")) {
        if (pt.size() != 2) throw Error(where + ": a point needs [x, y]");
        panel.points.emplace_back(finite_number(pt[0], where + ": a point's x"), finite_number(pt[1], where + ": a point's y"));
      }
      for (const auto& c : jp.at("curves")) {
        std::vector<double> coefficients = c.at("coefficients").get<std::vector<double>>();
        if (coefficients.size() > 16) throw Error(where + ": a curve has more than 16 coefficients");
        for (double k : coefficients) finite_number(k, where + ": a curve's coefficient");
        panel.curves.push_back({c.at("label").get<std::string>(), std::move(coefficients)});
      }
      draw_plot_panel(img, k++ * pw, 0, pw, H, panel, style);
    }
    save_image_safely(img, p.at("output").get<std::string>());
  }
  return 0;
}

// eval --report's images: heat maps of given per-vertex values and blend-polynomial plots.
int run_job(const Options& o) {
  std::ifstream f(o.job);
  if (!f) throw Error(o.job + ": cannot read the render job");
  try {
    return render_job(o, nlohmann::json::parse(f));
  } catch (const nlohmann::json::exception& e) {
    const std::string text = e.what();
    const size_t tag_end = text.find("] ");
    throw Error(o.job + ": not a render job as `eval --report` writes it (" +
                (tag_end == std::string::npos ? text : text.substr(tag_end + 2)) + ")");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torqueskin preview: ray-cast renders of a fitted asset at several torques (PNG/EXR by extension), or an error heat map"};
  Options o;
  app.add_option("model", o.model, "Fitted asset (.glb/.gltf with TSK_torque_skinning)")->check(CLI::ExistingFile);
  auto* pose =
      app.add_option("--pose", o.pose, "glTF whose nodes give the pose (default: the rest pose; with --error-against: the example's)")
          ->check(CLI::ExistingFile);
  auto* torques =
      app.add_option(
             "--torques", o.torques,
             "Torques, one panel each: a one-channel model takes numbers, min or max separated by commas (default: min, middle, max "
             "of the trained range); a several-channel model takes panels separated by ';' (or the option repeated), each min (every "
             "channel at its minimum), max, or JOINT=V[,JOINT=V...] (the others at their minimum) (default: min;max;the left side at "
             "maximum)")
          ->allow_extra_args(false);
  auto* heat = app.add_flag("--channel-heat", o.channel_heat,
                            "One panel per torque channel at its maximum (the others at their minimum), coloured by how far it moved from "
                            "every channel at its minimum, each panel on its own peak (--tint-scale MM: all on one scale)");
  app.add_option("--view", o.view,
                 "fit: along the direction the meshes spread least (default for one channel); front / back / side: a standing figure, "
                 "glTF's +Y up, seen from +Z / -Z / +X (its left) (default front for several channels)")
      ->check(CLI::IsMember({"fit", "front", "back", "side"}));
  auto* error = app.add_option("--error-against", o.error_against,
                               "Example .glb: render the squared error per vertex against it (torque from its asset.extras or --torques)")
                    ->check(CLI::ExistingFile)
                    ->excludes(heat);
  auto* animation = app.add_option("--animation", o.animation,
                                   "A contact sheet of this clip (name or index): one panel per --frames time, posed and torqued as the "
                                   "clip gives it, tinted by how far the torque moved it");
  app.add_option("--frames", o.frames,
                 "With --animation: A:B:STEP, the times (seconds) of the panels, within the clip's range, at most 16 (4 per row) "
                 "(default: 8 times spread over the clip)")
      ->needs(animation);
  animation->excludes(pose)->excludes(torques)->excludes(heat)->excludes(error);  // the clip gives pose and torques
  app.add_option("-o,--output", o.output, "Output image: .png, .exr, ... (OpenImageIO picks the format by extension)");
  app.add_option("--width", o.width, "Sheet width in pixels (default 256 per panel)")->check(CLI::Range(16, 16384));
  app.add_option("--height", o.height, "Sheet height in pixels (default 320 per row; 480 seen front, back or side)")
      ->check(CLI::Range(16, 16384));
  app.add_option("--tint-scale", o.tint_scale_mm, "Displacement (mm) drawn at full tint (default: the sheet's largest), to compare sheets")
      ->check(CLI::Validator(
          [](std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return text.empty() || *end != '\0' || !std::isfinite(v) ? "needs a finite number (got '" + text + "')" : std::string();
          },
          "NUMBER"))
      ->check(CLI::Range(0.0, 1e6));
  app.add_flag("--builtin-font", o.builtin_font,
               "Label with the built-in bitmap font even where a system font exists (reproducible pixels)");
  app.add_flag("-q,--quiet", o.quiet, "No warnings on stderr");
  app.add_option_function<std::string>(
         "--missing-joints",
         [](const std::string& policy) {
           tsk::set_missing_joints(policy == "rest" ? tsk::MissingJoints::rest : tsk::MissingJoints::refuse);
         },
         "A --pose or --error-against file lacking some of the rig's skin joints: refuse (default) or rest (keep them at rest, "
         "with a warning)")
      ->check(CLI::IsMember({"refuse", "rest"}));
  app.add_option("--job", o.job, "Render the images of an `eval --report` job file (internal)")->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  tsk::install_temp_file_cleanup();
  try {
    if (!o.output.empty()) tsk::check_output_path(o.output, "-o");
    if (!o.job.empty()) return run_job(o);
    if (o.model.empty() || o.output.empty()) {
      std::fprintf(stderr, "error: preview needs MODEL and -o SHEET.png (see --help)\n");
      return 2;
    }
    return preview(o);
  } catch (const tsk::Error& e) {
    return tsk::cli::report_failure(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", tsk::cli::describe_unexpected(e).c_str());
    return 2;
  }
}
