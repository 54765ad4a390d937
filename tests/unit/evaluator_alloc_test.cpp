// The per-frame evaluation never allocates: every heap allocation during evaluate() is counted.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "fit/example_set.h"
#include "synth/limb_samples.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(Evaluator, EvaluateDoesNotAllocate) {
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("tsk_alloc_" + std::to_string(::getpid()))).string();
  tsk::synth::write_limb_samples(tsk::synth::Limb::Leg, dir, {});
  const tsk::ExampleSet set = tsk::load_example_set(dir + "/manifest.json");
  for (auto formulation : {tsk::Formulation::LbsRelative, tsk::Formulation::Paper, tsk::Formulation::Rest, tsk::Formulation::RestLinear}) {
    tsk::FitOptions opt;
    opt.formulation = formulation;
    const tsk::TorqueModel model = tsk::fit_model(set, opt);
    tsk::Evaluator ev(model, set.rig, set.skeleton);
    std::vector<float> pos(3 * set.rig.vertex_count()), nrm(pos.size());
    ev.evaluate(set.examples[3].local.data(), 10.0, pos.data(), nrm.data());  // first frame: warm
    g_allocations = 0;
    g_counting = true;
    for (size_t i = 0; i < set.examples.size(); ++i)
      ev.evaluate(set.examples[i].local.data(), set.examples[i].torque, pos.data(), nrm.data());
    ev.evaluate_lbs(set.examples[7].local.data(), pos.data(), nrm.data());
    ev.evaluate_lbs_welded(set.examples[7].local.data(), pos.data(), nrm.data());  // bench's second baseline
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << tsk::formulation_name(formulation);
  }
  // The counter works: an allocation inside the window is seen.
  g_allocations = 0;
  g_counting = true;
  auto* probe = new std::vector<int>(100);
  g_counting = false;
  delete probe;
  EXPECT_GE(g_allocations.load(), 1);
}
