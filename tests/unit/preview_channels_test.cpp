// `torqueskin preview` of a several-channel model (layout version 2): the torque sheet (every channel
// at its minimum, at its maximum, one side loaded), the per-channel heat maps and --torques' panel
// specs, on a two-channel arm, read back as PPM images (OpenImageIO picks the format by extension).
//
// The model: the arm sample's rig and training poses with two synthetic muscles in rest space, an
// elbow channel bulging the upper arm two thirds down and a shoulder channel bulging its top, their
// torques varied independently (the data of several_channels_test), fitted with rest-linear.
#include <gtest/gtest.h>
#include <torqueskin/fit.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fit/example_set.h"
#include "fit/unskinned_shape.h"
#include "model/vertex_skinning.h"

namespace fs = std::filesystem;
using namespace tsk;

namespace {

const std::string kArm = std::string(TSK_SOURCE_DIR) + "/samples/arm";

// A smooth outward bump of the rest shape around `centre` (radius r).
std::vector<Vec3> bump(const ExampleSet& set, const Vec3& centre, double radius, double height) {
  std::vector<Vec3> out(set.rest.size(), Vec3::Zero());
  for (size_t v = 0; v < set.rest.size(); ++v) {
    const double d = (set.rest[v] - centre).norm() / radius;
    if (d < 1.0) out[v] = height * (1.0 - d * d) * (1.0 - d * d) * (set.rest[v] - centre).normalized();
  }
  return out;
}

// The two-channel model, fitted once per test run and written beside the scratch images.
const std::string& two_channel_model() {
  static const std::string path = [] {
    ExampleSet set = load_example_set(kArm + "/manifest.json");
    const int elbow = set.skeleton.find("elbow", true), shoulder = set.skeleton.find("shoulder", true);
    set.channels = {{"elbow", elbow, 0.0, 40.0, "N*m"}, {"shoulder", shoulder, 0.0, 20.0, "N*m"}};
    std::vector<Mat4> world;
    compute_world(set.skeleton, set.skeleton.rest_local, world);
    const Vec3 ps = world[shoulder].block<3, 1>(0, 3), pe = world[elbow].block<3, 1>(0, 3);
    const double len = (pe - ps).norm();
    const std::vector<Vec3> b_elbow = bump(set, ps + 0.65 * (pe - ps), 0.3 * len, 0.03 * len);
    const std::vector<Vec3> b_shoulder = bump(set, ps + 0.12 * (pe - ps), 0.25 * len, 0.025 * len);
    const std::vector<Mat3> rest_inverse = rest_skinning_inverse(set);
    for (size_t i = 0; i < set.examples.size(); ++i) {
      Example& e = set.examples[i];
      const double tau_s = 5.0 * static_cast<double>((i * 3 + i / 6) % 5);
      e.torques = {e.torque, tau_s};
      const double g1 = std::pow(e.torque / 40.0, 1.5), g2 = std::sqrt(tau_s / 20.0);
      std::vector<Mat4> w, jm;
      compute_world(set.skeleton, e.local, w);
      joint_matrices(set.rig, w, jm);
      for (size_t v = 0; v < e.shape.size(); ++v)
        e.shape[v] = e.lbs[v] + rest_offset_map(set.rig, jm.data(), set.weld.representative[v], rest_inverse[v]) *
                                    (g1 * b_elbow[v] + g2 * b_shoulder[v]);
    }
    FitOptions o;
    o.formulation = Formulation::RestLinear;
    o.threads = 2;
    const fs::path dir = fs::path(TSK_SCRATCH_DIR);
    fs::create_directories(dir);
    std::string out = (dir / "two_channels.glb").string();
    write_fitted_asset(set.manifest.rig, fit_model(set, o), out);
    return out;
  }();
  return path;
}

bool preview_built() { return fs::exists(fs::path(TSK_CLI).parent_path() / "torqueskin-preview"); }

struct Outcome {
  int rc;
  std::string err;
};

Outcome preview(const std::string& args) {
  // One stderr file per test: ctest runs the tests of this file as parallel processes.
  const std::string err_file =
      (fs::path(TSK_SCRATCH_DIR) / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".stderr")).string();
  const int rc = std::system(
      (std::string(TSK_CLI) + " preview " + two_channel_model() + " --builtin-font " + args + " >/dev/null 2>" + err_file).c_str());
  std::ifstream in(err_file);
  std::ostringstream s;
  s << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, s.str()};
}

// A binary PPM (P6, maxval 255) as OpenImageIO writes it.
struct Ppm {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  std::array<int, 3> at(int x, int y) const {
    const size_t i = 3 * (static_cast<size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

Ppm read_ppm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int maxval = 0;
  Ppm p;
  in >> magic >> p.width >> p.height >> maxval;
  in.get();
  if (magic != "P6" || maxval != 255 || p.width <= 0 || p.height <= 0) throw Error(path + ": not a binary 8-bit PPM");
  p.rgb.resize(3 * static_cast<size_t>(p.width) * p.height);
  in.read(reinterpret_cast<char*>(p.rgb.data()), static_cast<std::streamsize>(p.rgb.size()));
  if (!in) throw Error(path + ": truncated PPM");
  return p;
}

std::string scratch(const std::string& name) { return (fs::path(TSK_SCRATCH_DIR) / name).string(); }

// Pixels of the tint's warm end (the sheet tints grey → orange by displacement): strongly red over blue.
int warm_pixels(const Ppm& img, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto c = img.at(x, y);
      n += c[0] > c[2] + 60;
    }
  return n;
}

// The hot end of the heat map (viridis' yellow-green: red and green well above blue), and where.
struct Hot {
  int count = 0;
  double mean_x = 0, mean_y = 0;
};
Hot hot_pixels(const Ppm& img, int x0, int x1, int y0) {
  Hot h;
  for (int y = y0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto c = img.at(x, y);
      if (c[1] > 150 && c[0] > 100 && c[2] < 90) ++h.count, h.mean_x += x - x0, h.mean_y += y;
    }
  if (h.count) h.mean_x /= h.count, h.mean_y /= h.count;
  return h;
}

}  // namespace

// Default sheet: three panels (all minimum, all maximum, the first half loaded: the arm's channel
// names say no side), the first untinted (it is the reference), the loaded ones tinted, all-max most.
TEST(PreviewChannels, TorqueSheetDefault) {
  if (!preview_built()) GTEST_SKIP() << "torqueskin-preview not built (TSK_BUILD_RENDER=OFF)";
  const std::string out = scratch("sheet.ppm");
  const Outcome r = preview("--view fit -o " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Ppm img = read_ppm(out);
  ASSERT_EQ(img.width, 3 * 256);
  ASSERT_EQ(img.height, 320);
  const int w = img.width / 3;
  const int min_panel = warm_pixels(img, 0, w), max_panel = warm_pixels(img, w, 2 * w), half_panel = warm_pixels(img, 2 * w, 3 * w);
  EXPECT_EQ(min_panel, 0);
  EXPECT_GT(max_panel, 200);
  EXPECT_GT(half_panel, 50);
  EXPECT_LT(half_panel, max_panel);
  // The default view of a several-channel model is the front; the sheet is taller then.
  ASSERT_EQ(preview("-o " + out).rc, 0);
  EXPECT_EQ(read_ppm(out).height, 480);
}

// Panels given as specs: `min`, `max`, JOINT=V; ';' separates panels and the option repeats.
TEST(PreviewChannels, TorqueSheetSpecs) {
  if (!preview_built()) GTEST_SKIP() << "torqueskin-preview not built (TSK_BUILD_RENDER=OFF)";
  const std::string out = scratch("specs.ppm");
  const Outcome r = preview("--view fit --torques 'min;shoulder=20' --torques elbow=40,shoulder=20 --torques max -o " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Ppm img = read_ppm(out);
  ASSERT_EQ(img.width, 4 * 256);
  const int w = 256;
  EXPECT_EQ(warm_pixels(img, 0, w), 0);
  // elbow=40,shoulder=20 is every channel at its maximum: the same render as `max`.
  for (int y = 30; y < img.height - 20; ++y)
    for (int x = 8; x < w; ++x) ASSERT_EQ(img.at(2 * w + x, y), img.at(3 * w + x, y)) << x << "," << y;
  EXPECT_GT(warm_pixels(img, 2 * w, 3 * w), warm_pixels(img, w, 2 * w));
  // Out of the trained range: drawn, with a warning naming the panel.
  const Outcome range = preview("--torques elbow=50 -o " + out);
  EXPECT_EQ(range.rc, 0) << range.err;
  EXPECT_NE(range.err.find("panel 1"), std::string::npos) << range.err;
  EXPECT_NE(range.err.find("outside the trained range"), std::string::npos) << range.err;
}

// Bad panel specs: exit 2, the panel named by number and text, the channels listed.
TEST(PreviewChannels, BadPanelSpecsAreNamed) {
  if (!preview_built()) GTEST_SKIP() << "torqueskin-preview not built (TSK_BUILD_RENDER=OFF)";
  const std::string out = scratch("bad.ppm");
  fs::remove(out);
  struct Case {
    std::string torques, fragments[2];
  };
  const Case cases[] = {
      {"'min;knee=3'", {"panel 2 ('knee=3')", "elbow, shoulder"}},
      {"25", {"panel 1 ('25')", "2 torque channels"}},
      {"'min;;max'", {"panel 2 ('')", "is empty"}},
      {"elbow=abc", {"panel 1 ('elbow=abc')", "finite number"}},
      {"elbow=1,elbow=2", {"panel 1", "given twice"}},
      {"'min;min;min;min;min;min;min;min;min;min;min;min;min;min;min;min;max'", {"17 panels", "at most 16"}},
  };
  for (const Case& c : cases) {
    const Outcome r = preview("--torques " + c.torques + " -o " + out);
    EXPECT_EQ(r.rc, 2) << c.torques;  // a bad option
    for (const std::string& f : c.fragments) EXPECT_NE(r.err.find(f), std::string::npos) << c.torques << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.torques;
  }
}

// --channel-heat: one panel per channel plus a colour bar, each on its own peak; each panel's hot region is that channel's
// muscle (the elbow's two thirds down the upper arm, the shoulder's at its top: apart in the image).
TEST(PreviewChannels, ChannelHeat) {
  if (!preview_built()) GTEST_SKIP() << "torqueskin-preview not built (TSK_BUILD_RENDER=OFF)";
  const std::string out = scratch("heat.ppm");
  const Outcome r = preview("--channel-heat --view fit -o " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Ppm img = read_ppm(out);
  ASSERT_EQ(img.width, 2 * 256 + 110);
  const int top = 3 * 16 + 2;  // three label lines
  const Hot elbow = hot_pixels(img, 0, 256, top), shoulder = hot_pixels(img, 256, 512, top);
  EXPECT_GT(elbow.count, 20);
  EXPECT_GT(shoulder.count, 5);
  EXPECT_GT(std::hypot(elbow.mean_x - shoulder.mean_x, elbow.mean_y - shoulder.mean_y), 30.0)
      << "elbow's hot pixels at " << elbow.mean_x << "," << elbow.mean_y << ", shoulder's at " << shoulder.mean_x << "," << shoulder.mean_y;
  // A figure's default view (front) gets a second row, seen from behind.
  ASSERT_EQ(preview("--channel-heat -o " + out).rc, 0);
  EXPECT_EQ(read_ppm(out).height, 2 * 480);
  // --channel-heat and --error-against are different images.
  EXPECT_EQ(preview("--channel-heat --error-against " + kArm + "/examples/000.glb -o " + out).rc, 2);
}

// --error-against on a several-channel model takes the example's torques as one panel.
TEST(PreviewChannels, ErrorAgainst) {
  if (!preview_built()) GTEST_SKIP() << "torqueskin-preview not built (TSK_BUILD_RENDER=OFF)";
  const std::string out = scratch("error.ppm"), example = kArm + "/examples/011.glb";
  const Outcome ok = preview("--error-against " + example + " --torques elbow=20,shoulder=5 -o " + out);
  ASSERT_EQ(ok.rc, 0) << ok.err;
  EXPECT_EQ(read_ppm(out).width, 420);
  const Outcome none = preview("--error-against " + example + " -o " + out);
  EXPECT_NE(none.rc, 0);
  EXPECT_NE(none.err.find("give the example's torques"), std::string::npos) << none.err;
  const Outcome two = preview("--error-against " + example + " --torques 'min;max' -o " + out);
  EXPECT_NE(two.rc, 0);
  EXPECT_NE(two.err.find("give one"), std::string::npos) << two.err;
}

// --animation on a several-channel model: tests/cli/preview_make_clip.py adds a clip bending the elbow
// and driving both channels (torques/K/value) from their minimum to their maximum and back over 3 s.
TEST(PreviewChannels, AnimationContactSheet) {
  if (!preview_built()) GTEST_SKIP() << "torqueskin-preview not built (TSK_BUILD_RENDER=OFF)";
  const std::string clip = scratch("two_channels_clip.glb"), out = scratch("clip.ppm");
  ASSERT_EQ(std::system(("python3 " + std::string(TSK_SOURCE_DIR) + "/tests/cli/preview_make_clip.py " + two_channel_model() + " " + kArm +
                         "/examples elbow " + clip)
                            .c_str()),
            0);
  const std::string cli =
      std::string(TSK_CLI) + " preview " + clip + " --builtin-font --view fit --animation curl --frames 0:3:1.5 -o " + out;
  ASSERT_EQ(std::system(cli.c_str()), 0) << cli;
  const Ppm img = read_ppm(out);
  ASSERT_EQ(img.width, 3 * 256);
  // Torques at their minimum at 0 s and 3 s (no tint), at their maximum at 1.5 s.
  EXPECT_EQ(warm_pixels(img, 0, 256), 0);
  EXPECT_GT(warm_pixels(img, 256, 512), 200);
  EXPECT_EQ(warm_pixels(img, 512, 768), 0);
}
