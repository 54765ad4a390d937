// `torqueskin torque MODEL --animation NAME --payload MASS@JOINT [--density D] [--channel JOINT] -o OUT`:
// the torque channel's joint's moment over a clip by inverse dynamics (docs/dynamics.md), written as
// the clip's torque track; the unclamped peak, lowest and mean torque on stdout.
#include <torqueskin/dynamics.h>

#include <cstdio>

#include "commands.h"
#include "exit_status.h"
#include "log.h"

namespace tsk::cli {

int run_torque(const GlobalArgs& global, const TorqueArgs& args) {
  try {
    ClipTorqueOptions options;
    options.clip = args.animation;
    options.density = args.density;
    options.channel = args.channel;
    options.node = args.node;
    options.rate = args.rate;
    for (const auto& [mass, joint] : args.payloads) options.payloads.push_back({mass, joint});
    const ClipTorqueReport r = write_clip_torque(args.model, args.output, options);
    for (const auto& w : r.warnings) warn(w);
    std::printf("clip %s: %zu frames over %s..%s s (%s fps); joint %s, chain mass %s kg\n", r.clip.c_str(), r.frames,
                readable_number(r.start).c_str(), readable_number(r.end).c_str(), readable_number(args.rate).c_str(),
                r.channel_joint.c_str(), readable_number(r.chain_mass).c_str());
    std::printf("torque (unclamped): peak %s, lowest %s, mean %s %s\n", readable_number(r.peak).c_str(), readable_number(r.lowest).c_str(),
                readable_number(r.mean).c_str(), r.unit.c_str());
    if (global.verbose)
      log_line(global, "mesh volume " + readable_number(r.closed_volume) + " m^3, segments " + readable_number(r.segments_volume) +
                           " m^3; inverse dynamics " + readable_number(r.seconds) + " s");
    log_line(global, std::string(r.replaced ? "replaced" : "wrote") + " the torque track of clip '" + r.clip + "' in " + args.output);
    return finish_stdout(0);
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
