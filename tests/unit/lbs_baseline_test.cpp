// The bench's two LBS baselines agree: skinning welded vertices once and scattering them to their
// glTF copies (evaluate_lbs_welded) gives what skinning every glTF vertex gives (evaluate_lbs), on
// split meshes: the arm's UV seam duplicates a vertex per ring; Fox (../shared/data, skipped without
// it unless TSK_REQUIRE_SHARED_DATA=1) is split at every triangle, 1,728 glTF vertices on 290 welded.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>
#include <torqueskin/synth.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "fit/example_set.h"
#include "synth/limb_samples.h"

namespace {
namespace fs = std::filesystem;

std::string scratch(const std::string& name) { return (fs::temp_directory_path() / (name + std::to_string(::getpid()))).string(); }

// Fits the examples of `dir` and compares both baselines at every training pose.
void expect_baselines_agree(const std::string& manifest) {
  const tsk::ExampleSet set = tsk::load_example_set(manifest);
  const tsk::TorqueModel model = tsk::fit_model(set, {});
  ASSERT_LT(model.welded_count(), set.rig.vertex_count());  // the mesh is split
  tsk::Evaluator ev(model, set.rig, set.skeleton);
  const size_t nv = set.rig.vertex_count();
  std::vector<float> pos(3 * nv), nrm(3 * nv), wpos(3 * nv, -1.f), wnrm(3 * nv, -1.f);
  for (const tsk::Example& e : set.examples) {
    ev.evaluate_lbs(e.local.data(), pos.data(), nrm.data());
    ev.evaluate_lbs_welded(e.local.data(), wpos.data(), wnrm.data());
    for (size_t v = 0; v < nv; ++v) {
      const tsk::Vec3 a(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]), b(wpos[3 * v], wpos[3 * v + 1], wpos[3 * v + 2]);
      EXPECT_LE((a - b).norm(), 1e-6 * std::max(1.0, a.norm())) << "vertex " << v;
      const tsk::Vec3 n(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]), m(wnrm[3 * v], wnrm[3 * v + 1], wnrm[3 * v + 2]);
      EXPECT_LE((n - m).norm(), 1e-6) << "vertex " << v;
    }
  }
}
}  // namespace

TEST(LbsBaseline, WeldedLbsEqualsLbsOfEveryVertex) {
  const std::string dir = scratch("tsk_lbs_welded_");
  tsk::synth::SynthOptions coarse;
  coarse.rings = 12;
  coarse.segments = 10;
  tsk::synth::write_limb_samples(tsk::synth::Limb::Arm, dir, coarse);
  expect_baselines_agree(dir + "/manifest.json");
  fs::remove_all(dir);
}

TEST(LbsBaseline, WeldedLbsEqualsLbsOnFox) {
  const std::string rig = std::string(TSK_SHARED_DIR) + "/data/Fox/glTF-Binary/Fox.glb";
  if (!fs::is_regular_file(rig)) {
    const char* required = std::getenv("TSK_REQUIRE_SHARED_DATA");
    if (required && std::string(required) == "1") FAIL() << rig << " not found, and TSK_REQUIRE_SHARED_DATA=1";
    GTEST_SKIP() << rig << " not found";
  }
  const std::string dir = scratch("tsk_lbs_welded_fox_");
  tsk::synth::RigSynthOptions o;
  o.rig = rig;
  tsk::synth::write_rig_samples(dir, o);
  expect_baselines_agree(dir + "/manifest.json");
  fs::remove_all(dir);
}
