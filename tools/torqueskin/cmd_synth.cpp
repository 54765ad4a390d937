// `torqueskin synth arm|leg -o DIR`: writes a sample limb (rig, examples from the muscle model,
// manifests); the generator and the file contract are in libtorqueskin/src/synth and samples/README.md.
#include <torqueskin/types.h>

#include <chrono>
#include <exception>
#include <string>

#include "commands.h"
#include "log.h"
#include "synth/limb_samples.h"

namespace tsk::cli {

int run_synth(const GlobalArgs& global, const SynthArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  try {
    const synth::Limb limb = synth::parse_limb(args.what);
    synth::SynthOptions options;
    options.rings = args.rings;
    options.segments = args.segments;
    options.angles = args.angles;
    options.torques = args.torques;
    const synth::SynthResult r = synth::write_limb_samples(limb, args.output_dir, options);
    const std::string& d = r.dir;
    log_line(global, "wrote " + d + "/rig.glb (" + std::to_string(r.vertices) + " vertices, " + std::to_string(r.triangles) +
                         " triangles)");
    log_line(global, "wrote " + d + "/manifest.json and " + std::to_string(r.examples) + " examples in " + d + "/examples/");
    log_line(global, "wrote " + d + "/heldout.json and " + std::to_string(r.heldout) + " held-out examples in " + d + "/heldout/");
    if (global.verbose) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "synth: %.3f s\n", s);
    }
    return 0;
  } catch (const Error& e) {
    return report_error(e.what(), 1);
  } catch (const std::exception& e) {
    return report_error(std::string("synth failed: ") + e.what(), 2);
  }
}

}  // namespace tsk::cli
