// Uses the installed package the way an engine's build would: the model type, the error type, the
// GLSL runtime's layout header and its shipped shaders; and links a fit entry point, so the static
// archive's link interface (Ceres, draco, Threads) must be complete.
#include <torqueskin/evaluate.h>
#include <torqueskin/fit.h>
#ifdef TSK_SHADER_DIR
#include <torqueskin/runtime_glsl/tsk_layout.h>
#endif

#include <cstdio>
#include <filesystem>
#include <string>

int main() {
  int failures = 0;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) {
      std::fprintf(stderr, "consumer: FAILED: %s\n", what.c_str());
      ++failures;
    }
  };

  tsk::TorqueModel model;
  model.feature_nodes = {3, 4};
  check(model.feature_count() == 2 * tsk::TorqueModel::kTermsPerJoint + 1, "TorqueModel::feature_count");
  check(std::string(tsk::formulation_name(tsk::Formulation::Paper)) == "paper", "formulation_name (from libtorqueskin.a)");

  try {
    throw tsk::Error("consumer: a complete sentence.");
  } catch (const std::runtime_error& e) {
    check(std::string(e.what()) == "consumer: a complete sentence.", "tsk::Error is a std::runtime_error");
  }

  // Referencing fit_model pulls the fitting code (and its Ceres solves) out of the archive.
  tsk::TorqueModel (*volatile fit)(const tsk::ExampleSet&, const tsk::FitOptions&, tsk::FitReport*) = &tsk::fit_model;
  check(fit != nullptr, "fit_model links");

#ifdef TSK_SHADER_DIR
  check(tsk::gpu::kMagic == 0x474B5354u && tsk::gpu::kPassCount == 8, "tsk_layout.h constants");
  namespace fs = std::filesystem;
  for (const char* pass : tsk::gpu::kPassNames) {
    const fs::path dir(TSK_SHADER_DIR);
    for (const fs::path& f : {dir / (std::string(pass) + ".comp"), dir / "spirv" / (std::string(pass) + ".spv"),
                              dir / "spirv" / (std::string(pass) + ".gl.spv")})
      check(fs::is_regular_file(f) && fs::file_size(f) > 0, "installed shader " + f.string());
  }
  std::printf("consumer: shaders in %s\n", TSK_SHADER_DIR);
#endif
  if (failures) return 1;
  std::printf("consumer: ok\n");
  return 0;
}
