// The bench's two LBS baselines agree: skinning welded vertices once and scattering them to their
// glTF copies (evaluate_lbs_welded) gives what skinning every glTF vertex gives (evaluate_lbs), on a
// split mesh (the arm's UV seam duplicates a vertex per ring).
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>

#include <algorithm>
#include <filesystem>

#include "fit/example_set.h"
#include "synth/limb_samples.h"

TEST(LbsBaseline, WeldedLbsEqualsLbsOfEveryVertex) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("tsk_lbs_welded_" + std::to_string(::getpid()))).string();
  tsk::synth::SynthOptions coarse;
  coarse.rings = 12;
  coarse.segments = 10;
  tsk::synth::write_limb_samples(tsk::synth::Limb::Arm, dir, coarse);
  const tsk::ExampleSet set = tsk::load_example_set(dir + "/manifest.json");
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
  fs::remove_all(dir);
}
