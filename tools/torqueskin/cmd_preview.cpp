// torqueskin-preview (run as `torqueskin preview`): ray-cast renders of a fitted asset at several
// torques side by side, tinted by how far each panel moved from the first torque's shape (the
// analog of the paper's Figs. 7–8); with --error-against, the per-vertex squared error against an
// example as a heat map with a colour bar. `--job FILE` draws the images of `eval --report`.
// A separate executable: it links Embree and OpenImageIO, which the other commands must not load.
#include <CLI/CLI.hpp>
#include <render/colormap.h>  // torqueskin_render's public headers
#include <render/image.h>
#include <render/plot.h>
#include <render/raycast.h>
#include <render/text.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/examples.h>
#include <torqueskin/fitted_asset.h>
#include <torqueskin/output_safety.h>
#include <torqueskin/pose.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <limits>
#include <sstream>

#include "exit_status.h"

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
  std::string model, pose, torques, error_against, output, job;
  int width = 0, height = 0;   // the sheet; 0 = default
  double tint_scale_mm = 0.0;  // displacement shown at full tint; 0 = the sheet's largest
  bool builtin_font = false, quiet = false;
};

const Rgb kBlack{0.f, 0.f, 0.f};

// Embree aborts on a non-finite or huge vertex and reads out of bounds on a bad index: every mesh is
// checked before it is rendered. 1e6 m bounds any limb; beyond it the camera's arithmetic breaks down.
constexpr double kMaxCoordinate = 1e6;
constexpr size_t kMaxPanels = 16;  // a sheet of 16 panels is 4096 px wide; more is a slow unreadable strip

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

std::vector<double> parse_torques(const std::string& list) {
  std::vector<double> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') ++used;
    if (used != item.size() || !std::isfinite(v))
      throw Error("--torques: '" + item + "' is not a number (give a comma-separated list, e.g. 0,60,120)");
    out.push_back(v);
  }
  if (out.empty()) throw Error("--torques: the list is empty");
  if (out.size() > kMaxPanels)
    throw Error("--torques: " + std::to_string(out.size()) + " torques; a sheet holds at most " + std::to_string(kMaxPanels) +
                " panels: give fewer (or render several sheets)");
  return out;
}

// The example's shape per glTF vertex (world space), its pose, and its torque from asset.extras when present.
ExampleShape example_shape(const std::string& path, const FittedAsset& asset, std::vector<float>& positions, double* torque) {
  ExampleShape ex = load_example_shape(path, asset.skeleton, asset.skeleton.name[asset.model.mesh_node], asset.geometry);
  for (const Vec3& p : ex.positions)
    for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(p[c]));
  if (ex.torque) *torque = *ex.torque;
  return ex;
}

std::string torque_label(double t, const std::string& unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "torque %g %s", t, unit.c_str());
  return buf;
}

int preview(const Options& o) {
  const FittedAsset asset = load_fitted_asset(o.model);
  if (asset.model.several_channels())
    throw Error(o.model + ": the model has " + std::to_string(asset.model.channels.size()) +
                " torque channels; preview draws one-channel models so far (pose it with `torqueskin pose --torque JOINT=T,...`)");
  std::vector<std::string> warnings = asset.warnings;
  const TextStyle style{12, o.builtin_font};
  Evaluator ev(asset.model, asset.geometry, asset.skeleton);
  std::vector<float> pos(3 * asset.geometry.vertex_count());
  std::vector<Mat4> local = asset.skeleton.rest_local;
  if (!o.pose.empty()) local = load_pose(o.pose, asset.skeleton, &warnings);

  if (!o.error_against.empty()) {
    double torque = std::numeric_limits<double>::quiet_NaN();
    std::vector<float> target;
    const ExampleShape ex = example_shape(o.error_against, asset, target, &torque);
    if (!o.torques.empty()) torque = parse_torques(o.torques).front();
    if (std::isnan(torque)) throw Error(o.error_against + ": has no asset.extras.torque; give the example's torque with --torques T");
    if (o.pose.empty()) {
      local = ex.local;
      warnings.insert(warnings.end(), ex.pose_warnings.begin(), ex.pose_warnings.end());
    }
    ev.evaluate(local.data(), torque, pos.data(), nullptr);
    RenderMesh m = mesh_of(pos, asset.geometry);
    check_render_mesh(
        m, o.model + " posed by " + (o.pose.empty() ? o.error_against : o.pose) + " at " + torque_label(torque, asset.model.torque_unit));
    std::vector<double> err(asset.geometry.vertex_count());
    double hi = 0.0;
    for (size_t v = 0; v < err.size(); ++v) {
      double s = 0.0;
      for (int c = 0; c < 3; ++c) s += (double(pos[3 * v + c]) - target[3 * v + c]) * (double(pos[3 * v + c]) - target[3 * v + c]);
      err[v] = s;
      hi = std::max(hi, s);
    }
    for (double e : err) {
      const Rgb c = heat_color(hi > 0 ? e / hi : 0.0);
      m.colors.insert(m.colors.end(), c.begin(), c.end());
    }
    const int W = o.width ? o.width : 420, H = o.height ? o.height : 320, bar = std::min(110, W / 3);
    Image img(W, H);
    const int top = style.size + 6;
    render_mesh(m, frame_meshes({&m}, double(W - bar) / (H - top)), img, 0, top, W - bar, H - top);
    draw_text(img, 4, 2, torque_label(torque, asset.model.torque_unit) + " vs example", kBlack, style);
    draw_color_bar(img, W - bar + 6, 2, 14, H - 4, 0.0, hi, "sq. err. m^2", style);
    save_image_safely(img, o.output);
  } else {
    std::vector<double> torques;
    if (o.torques.empty()) {
      const double lo = asset.model.torque_min, hi = asset.model.torque_max;
      torques = {lo, 0.5 * (lo + hi), hi};
    } else {
      torques = parse_torques(o.torques);
    }
    std::vector<RenderMesh> meshes;
    for (double t : torques) {
      ev.evaluate(local.data(), t, pos.data(), nullptr);
      meshes.push_back(mesh_of(pos, asset.geometry));
      check_render_mesh(meshes.back(), o.model + " posed by " + (o.pose.empty() ? "its rest pose" : o.pose) + " at " +
                                           torque_label(t, asset.model.torque_unit));
    }
    // Tint: displacement from the first panel's shape, one scale for the sheet.
    double dmax = 0.0;
    std::vector<std::vector<double>> disp(meshes.size(), std::vector<double>(pos.size() / 3));
    for (size_t k = 0; k < meshes.size(); ++k)
      for (size_t v = 0; v < disp[k].size(); ++v) {
        double s = 0.0;
        for (int c = 0; c < 3; ++c) s += std::pow(double(meshes[k].positions[3 * v + c]) - meshes[0].positions[3 * v + c], 2);
        disp[k][v] = std::sqrt(s);
        dmax = std::max(dmax, disp[k][v]);
      }
    const Rgb base{0.78f, 0.78f, 0.78f}, warm{0.95f, 0.33f, 0.08f};
    for (size_t k = 0; k < meshes.size(); ++k)
      for (double d : disp[k]) {
        const double full = o.tint_scale_mm > 0 ? 1e-3 * o.tint_scale_mm : dmax;
        const float t = full > 0 ? static_cast<float>(std::min(1.0, d / full)) : 0.f;
        for (int c = 0; c < 3; ++c) meshes[k].colors.push_back(base[c] + t * (warm[c] - base[c]));
      }
    const int n = static_cast<int>(meshes.size());
    const int W = o.width ? o.width : 256 * n, H = o.height ? o.height : 320, pw = W / n;
    const int top = style.size + 6, bottom = style.size + 6;
    Image img(W, H);
    std::vector<const RenderMesh*> all;
    for (const auto& m : meshes) all.push_back(&m);
    const Camera cam = frame_meshes(all, double(pw) / (H - top - bottom));
    for (int k = 0; k < n; ++k) {
      render_mesh(meshes[k], cam, img, k * pw, top, pw, H - top - bottom);
      draw_text(img, k * pw + 4, 2, torque_label(torques[k], asset.model.torque_unit), kBlack, style);
      if (k) fill_rect(img, k * pw, 0, 1, H, {0.6f, 0.6f, 0.6f});
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "tint: moved vs first, max %.2f mm", 1000.0 * dmax);  // (keeps its meaning with --tint-scale)
    draw_text(img, 4, H - bottom + 3, buf, kBlack, style);
    save_image_safely(img, o.output);
  }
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
  app.add_option("--pose", o.pose, "glTF whose nodes give the pose (default: the rest pose; with --error-against: the example's)")
      ->check(CLI::ExistingFile);
  app.add_option("--torques", o.torques, "Comma-separated torques, one panel each (default: min, middle, max of the trained range)");
  app.add_option("--error-against", o.error_against,
                 "Example .glb: render the squared error per vertex against it (torque from its asset.extras or --torques)")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", o.output, "Output image: .png, .exr, ... (OpenImageIO picks the format by extension)");
  app.add_option("--width", o.width, "Sheet width in pixels (default 256 per panel)")->check(CLI::Range(16, 16384));
  app.add_option("--height", o.height, "Sheet height in pixels (default 320)")->check(CLI::Range(16, 16384));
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
