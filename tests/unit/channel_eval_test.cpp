// The degree study per torque channel (docs/eval.md "Several torque channels"): the cells derived from
// one fit equal fits from scratch bit for bit, a channel whose blend is truly quadratic is told so while
// a linear one is not, the groups of channels that share triangles, and the CSV read back per channel.
//
// The data: the arm sample's rig and 30 poses with two synthetic muscles (as several_channels_test):
// an elbow channel whose bulge grows linearly in its torque and a shoulder channel whose bulge grows
// with the square of its torque, the torques varied independently.
#include <gtest/gtest.h>
#include <torqueskin/eval.h>
#include <torqueskin/fit.h>
#include <torqueskin/stats.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "fit/example_set.h"
#include "fit/unskinned_shape.h"
#include "model/vertex_skinning.h"

using namespace tsk;

namespace {

const std::string kArm = std::string(TSK_SOURCE_DIR) + "/samples/arm";

// A smooth outward bump of the rest shape around `centre` (radius r).
std::vector<Vec3> bump(const ExampleSet& set, const Vec3& centre, double radius, double height) {
  std::vector<Vec3> out(set.rest.size(), Vec3::Zero());
  for (size_t v = 0; v < set.rest.size(); ++v) {
    const double d = (set.rest[v] - centre).norm() / radius;
    if (d >= 1.0) continue;
    out[v] = height * (1.0 - d * d) * (1.0 - d * d) * (set.rest[v] - centre).normalized();
  }
  return out;
}

// Shapes y = LBS + K(q)·(τ̂_e · bump_e + τ̂_s² · bump_s): the elbow's effect linear, the shoulder's quadratic.
ExampleSet linear_and_quadratic_channels() {
  ExampleSet set = load_example_set(kArm + "/manifest.json");
  const int elbow = set.skeleton.find("elbow", true), shoulder = set.skeleton.find("shoulder", true);
  set.channels = {{"elbow", elbow, 0.0, 40.0, "N*m"}, {"shoulder", shoulder, 0.0, 20.0, "N*m"}};
  std::vector<Mat4> world;
  compute_world(set.skeleton, set.skeleton.rest_local, world);
  const Vec3 p_shoulder = world[shoulder].block<3, 1>(0, 3), p_elbow = world[elbow].block<3, 1>(0, 3);
  const double len = (p_elbow - p_shoulder).norm();
  const std::vector<Vec3> bump_e = bump(set, p_shoulder + 0.65 * (p_elbow - p_shoulder), 0.3 * len, 0.03 * len);
  const std::vector<Vec3> bump_s = bump(set, p_shoulder + 0.15 * (p_elbow - p_shoulder), 0.25 * len, 0.05 * len);
  const std::vector<Mat3> rest_inverse = rest_skinning_inverse(set);
  for (size_t i = 0; i < set.examples.size(); ++i) {
    Example& e = set.examples[i];
    const double tau_s = 5.0 * static_cast<double>((i * 3 + i / 6) % 5);
    e.torques = {e.torque, tau_s};
    const double g_e = e.torque / 40.0, g_s = (tau_s / 20.0) * (tau_s / 20.0);
    std::vector<Mat4> w, jm;
    compute_world(set.skeleton, e.local, w);
    joint_matrices(set.rig, w, jm);
    for (size_t v = 0; v < e.shape.size(); ++v) {
      const Mat3 k = rest_offset_map(set.rig, jm.data(), set.weld.representative[v], rest_inverse[v]);
      e.shape[v] = e.lbs[v] + k * (g_e * bump_e[v] + g_s * bump_s[v]);
    }
  }
  return set;
}

const ExampleSet& two_channels() {
  static const ExampleSet set = linear_and_quadratic_channels();
  return set;
}

FitOptions rest_linear() {
  FitOptions o;
  o.formulation = Formulation::RestLinear;
  o.threads = 2;
  return o;
}

const ChannelDegreeStudy& in_sample_study() {
  static const ChannelDegreeStudy s = run_channel_degree_study(two_channels(), nullptr, StudyProtocol::InSample, 0, rest_linear());
  return s;
}

// As eval: on the channel's region.
DegreeRecommendation recommend(const ChannelDegreeCells& c) {
  const stats::CellGrid grid = degree_grid(c.cells, region_weld_map(c, two_channels().weld.weld_map), true);
  return recommend_degrees(grid, stats::two_way_anova(grid), 0.05);
}

}  // namespace

// Every cell of every channel (and of the group) is the model a fit at those degrees gives, bit for bit:
// a fit from scratch at (a, b) for every channel, with the channels not varied given the study fit's
// polynomials back.
TEST(ChannelDegreeStudy, EveryCellEqualsAFitFromScratch) {
  const ExampleSet& set = two_channels();
  const ChannelDegreeStudy& study = in_sample_study();
  ASSERT_EQ(study.channels.size(), 2u);
  std::vector<size_t> all(set.examples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  EXPECT_EQ(study.example, all);
  FitReport report;
  const TorqueModel fitted = fit_model(set, rest_linear(), &report);
  ASSERT_EQ(report.channel_w_r.size(), 2u);
  for (const auto& [fr, fs] : std::vector<std::pair<int, int>>{{1, 1}, {1, 3}, {3, 2}}) {
    FitOptions o = rest_linear();
    o.fr_degree = fr;
    o.fs_degree = fs;
    const TorqueModel scratch = fit_model(set, o);
    std::vector<ChannelDegreeCells> varied = study.channels;
    varied.insert(varied.end(), study.groups.begin(), study.groups.end());
    for (const ChannelDegreeCells& c : varied) {
      TorqueModel expected = scratch;
      for (size_t k = 0; k < 2; ++k)
        if (std::find(c.channels.begin(), c.channels.end(), k) == c.channels.end()) {
          expected.channels[k].rotation_blend = fitted.channels[k].rotation_blend;
          expected.channels[k].scale_blend = fitted.channels[k].scale_blend;
        }
      const TorqueModel derived = with_channel_blend_degrees(fitted, report, c.channels, fr, fs);
      for (size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(derived.channels[k].rotation_blend, expected.channels[k].rotation_blend) << c.name << " " << fr << "," << fs;
        EXPECT_EQ(derived.channels[k].scale_blend, expected.channels[k].scale_blend) << c.name << " " << fr << "," << fs;
        EXPECT_EQ(derived.channels[k].predictor_delta, expected.channels[k].predictor_delta);
        EXPECT_EQ(derived.channels[k].triangles, expected.channels[k].triangles);
      }
      EXPECT_EQ(derived.predictor_min, expected.predictor_min);
      EXPECT_EQ(model_squared_errors(expected, set, set, all), c.cell(fr, fs).squared) << c.name << " f_r " << fr << ", f_s " << fs;
    }
  }
}

TEST(ChannelDegreeStudy, AQuadraticChannelGetsAQuadraticAndALinearOneALine) {
  const ChannelDegreeStudy& study = in_sample_study();
  ASSERT_EQ(study.channels.size(), 2u);
  EXPECT_EQ(study.channels[0].name, "elbow");
  EXPECT_EQ(study.channels[1].name, "shoulder");
  const DegreeRecommendation elbow = recommend(study.channels[0]), shoulder = recommend(study.channels[1]);
  EXPECT_EQ(elbow.fr, 1);
  EXPECT_EQ(elbow.fs, 1);
  EXPECT_GE(std::max(shoulder.fr, shoulder.fs), 2) << "f_r " << shoulder.fr << ", f_s " << shoulder.fs;
  // The quadratic channel's linear cell is measurably worse than its best.
  EXPECT_GT(study.channels[1].cell(1, 1).mean(), 1.05 * study.channels[1].cell(shoulder.best_fr, shoulder.best_fs).mean());
  ASSERT_EQ(study.baselines.size(), 2u);
  EXPECT_EQ(study.baselines[1].method, "LBS");
  EXPECT_LT(study.channels[1].cell(2, 2).mean(), study.baselines[1].mean());
}

// A channel's region is the glTF vertices whose welded vertex is a corner of one of its triangles (a
// group's: the union), and measured there the quadratic shoulder is told apart more sharply than on
// the whole mesh.
TEST(ChannelDegreeStudy, EachChannelIsMeasuredOnTheVerticesItsTrianglesTouch) {
  const ExampleSet& set = two_channels();
  const ChannelDegreeStudy& study = in_sample_study();
  const TorqueModel fitted = fit_model(set, rest_linear());
  const std::vector<uint32_t>& weld = set.weld.weld_map;
  auto corners_of = [&](const std::vector<size_t>& channels) {
    std::set<uint32_t> welded;
    for (size_t k : channels)
      for (uint32_t t : fitted.channels[k].triangles) {
        const Triangle& tri = fitted.triangles[fitted.active_triangles[t]];
        welded.insert(tri.begin(), tri.end());
      }
    std::vector<uint32_t> gltf;  // mapped back to every glTF vertex welded onto them
    for (size_t v = 0; v < weld.size(); ++v)
      if (welded.count(weld[v])) gltf.push_back(static_cast<uint32_t>(v));
    return gltf;
  };
  std::vector<ChannelDegreeCells> all = study.channels;
  all.insert(all.end(), study.groups.begin(), study.groups.end());
  for (const ChannelDegreeCells& c : all) {
    ASSERT_GT(c.triangles, 0u) << c.name;
    const std::vector<uint32_t> expected = corners_of(c.channels);
    EXPECT_EQ(c.region, expected) << c.name;
    EXPECT_EQ(channel_region(fitted, c.channels), expected) << c.name;
    EXPECT_FALSE(c.region.empty()) << c.name;
    EXPECT_LT(c.region.size(), weld.size()) << c.name << ": the region is the whole mesh";
    const std::vector<uint32_t> sub = region_weld_map(c, weld);
    ASSERT_EQ(sub.size(), c.region.size());
    for (size_t i = 0; i < sub.size(); ++i) EXPECT_EQ(sub[i], weld[c.region[i]]);
  }
  // The quadratic shoulder is still told apart, with a larger F for its degrees on its region than on
  // every vertex (whose residual carries the elbow's errors and the unmoved vertices).
  const ChannelDegreeCells& shoulder = study.channels[1];
  const DegreeRecommendation r = recommend(shoulder);
  EXPECT_GE(std::max(r.fr, r.fs), 2) << "f_r " << r.fr << ", f_s " << r.fs;
  const stats::AnovaTable on_region = stats::two_way_anova(degree_grid(shoulder.cells, region_weld_map(shoulder, weld), true));
  const stats::AnovaTable everywhere = stats::two_way_anova(degree_grid(shoulder.cells, weld, true));
  EXPECT_LT(on_region.n, everywhere.n);
  EXPECT_LT(std::min(on_region.a.p, on_region.b.p), 0.05);
  EXPECT_GT(std::max(on_region.a.F, on_region.b.F), std::max(everywhere.a.F, everywhere.b.F));
}

TEST(ChannelDegreeStudy, GroupsAreTheChannelsSharingTriangles) {
  TorqueModel m;
  m.active_triangles.resize(8);
  m.channels.resize(4);
  m.channels[0].triangles = {0, 1};
  m.channels[1].triangles = {5};
  m.channels[2].triangles = {1, 2};
  m.channels[3].triangles = {2, 3, 7};
  EXPECT_EQ(overlapping_channel_groups(m), (std::vector<std::vector<size_t>>{{0, 2, 3}}));
  m.channels[2].triangles = {4};
  EXPECT_TRUE(overlapping_channel_groups(m).empty());
  // The study's groups are those of its fit.
  FitReport report;
  const TorqueModel fitted = fit_model(two_channels(), rest_linear(), &report);
  const std::vector<std::vector<size_t>> groups = overlapping_channel_groups(fitted);
  ASSERT_EQ(in_sample_study().groups.size(), groups.size());
  for (size_t g = 0; g < groups.size(); ++g) EXPECT_EQ(in_sample_study().groups[g].channels, groups[g]);
  if (!groups.empty()) {
    EXPECT_EQ(in_sample_study().groups[0].name, "elbow+shoulder");
  }
}

TEST(ChannelDegreeStudy, RefusesTheAngleProtocolsAndSkipsFoldsMissingAnEnd) {
  try {
    run_channel_degree_study(two_channels(), nullptr, StudyProtocol::LeaveOneAngleOut, 0, rest_linear());
    ADD_FAILURE() << "accepted leave-one-angle-out";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("use --protocol in-sample, loo or kfold=K, or --heldout"), std::string::npos) << e.what();
  }
  // kfold=5 holds out the elbow's torque level f in fold f (angle-major, 5 torques per angle): folds 0
  // and 4 leave the elbow without its minimum or maximum.
  const ChannelDegreeStudy s = run_channel_degree_study(two_channels(), nullptr, StudyProtocol::Folds, 5, rest_linear());
  ASSERT_EQ(s.skipped.size(), 2u);
  EXPECT_EQ(s.skipped[0].fold, 0u);
  EXPECT_NE(s.skipped[0].reason.find("channel 'elbow': no training example at its minimum torque"), std::string::npos)
      << s.skipped[0].reason;
  EXPECT_EQ(s.skipped[1].fold, 4u);
  EXPECT_EQ(s.example.size(), 18u);
  EXPECT_EQ(s.channels[0].cells[0].squared.size(), 18u);
}

// The CSV carries every channel's cells; read back per channel it gives each channel's grid exactly.
TEST(ChannelDegreeStudy, CsvRoundTripsPerChannel) {
  const ExampleSet& set = two_channels();
  const ChannelDegreeStudy& study = in_sample_study();
  const std::string path = testing::TempDir() + "/channel_degrees.csv";
  write_channel_degree_csv(path, study, set.weld.weld_map);
  const std::vector<stats::ChannelSamples> read = stats::read_channel_two_way_csv(path, {});
  ASSERT_EQ(read.size(), study.channels.size() + study.groups.size());
  for (size_t c = 0; c < read.size(); ++c) {
    const ChannelDegreeCells& cells = c < study.channels.size() ? study.channels[c] : study.groups[c - study.channels.size()];
    EXPECT_EQ(read[c].channel, cells.name);
    const stats::TwoWaySamples& s = read[c].samples;
    EXPECT_EQ(s.a.name, "fr_degree");
    EXPECT_EQ(s.b.name, "fs_degree");
    const stats::CellGrid from_csv = stats::cell_statistics({s.a.name, s.a.levels}, {s.b.name, s.b.levels}, s.a.index, s.b.index, s.value);
    const stats::CellGrid direct = degree_grid(cells.cells, region_weld_map(cells, set.weld.weld_map), false);
    EXPECT_EQ(s.value.size(), 9 * study.example.size() * cells.region.size()) << cells.name;  // the region's rows only
    ASSERT_EQ(from_csv.cells.size(), 9u);
    for (size_t i = 0; i < 9; ++i) {
      EXPECT_EQ(from_csv.cells[i].n, direct.cells[i].n);
      EXPECT_EQ(from_csv.cells[i].mean, direct.cells[i].mean) << cells.name << " cell " << i;  // 17 digits: exact
    }
  }
  // A one-channel CSV reads as one unnamed layout, as read_two_way_csv reads it.
  const std::string plain = testing::TempDir() + "/plain.csv";
  std::ofstream(plain) << "a,b,y\n1,1,0.5\n1,2,0.25\n2,1,1\n2,2,2\n";
  const std::vector<stats::ChannelSamples> one = stats::read_channel_two_way_csv(plain, {});
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].channel, "");
  EXPECT_EQ(one[0].samples.value, stats::read_two_way_csv(plain, {}).value);
}
