// libFuzzer target for fit's loader entry: the manifest, the rig or one example replaced by the
// input (tests/fuzz/fuzz_inputs.h), loaded through load_example_set_from_memory (the hardened glTF
// entry, the manifest reader, the example checks) and, when that succeeds, fitted. tsk::Error is the
// expected answer to bad input; any other exception, crash or sanitizer report is a finding.
#include <torqueskin/examples.h>
#include <torqueskin/fit.h>

#include <exception>

#include "fuzz_inputs.h"

namespace {

const char* const kFiles[] = {"manifest.json", "rig.glb", "examples/000.glb", "examples/004.glb"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (size_t(1) << 22)) return 0;
  static const std::map<std::string, std::string> files = tsk_fuzz::load_files();
  const tsk_fuzz::Mutation m = tsk_fuzz::split_input(data, size, std::size(kFiles));
  const std::string replaced = kFiles[m.target];
  const tsk::FileReader reader = [&](const std::string& uri) {
    if (uri == replaced) return m.bytes;
    const auto it = files.find(uri);
    if (it == files.end()) throw tsk::Error(uri + ": no such file in the fuzz sample");
    return it->second;
  };
  try {
    const std::string manifest = replaced == "manifest.json" ? m.bytes : files.at("manifest.json");
    const tsk::ExampleSet set = tsk::load_example_set_from_memory(manifest, "manifest.json", reader);
    tsk::FitOptions opt;
    opt.formulation = tsk::Formulation::LbsRelative;
    opt.threads = 1;
    (void)tsk::fit_model(set, opt);
  } catch (const tsk::Error&) {
    // a clear error: the expected answer to bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_fuzzer: raw library exception reached the caller: %s\n", e.what());
    __builtin_trap();
  }
  return 0;
}
