// `torqueskin synth arm|leg|twist -o DIR`: writes a sample limb (rig, examples from the muscle model,
// manifests); the generator and the file contract are in libtorqueskin/src/synth and samples/README.md.
// `torqueskin synth --from RIG [--joint J] [--mesh M] -o DIR`: the same muscle model on a joint of any
// skinned glTF (synth/rig_samples.h); the manifests reference RIG itself.
// `torqueskin synth makehuman [--body] --data DIR -o OUT`: the MakeHuman body, one arm or (--body) the
// whole body with eight torque channels (synth/makehuman_sample.h, synth/makehuman_body_sample.h).
#include <torqueskin/synth.h>
#include <torqueskin/types.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <string>

#include "commands.h"
#include "exit_status.h"
#include "log.h"

namespace tsk::cli {

namespace {

std::string fmt_vec(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buf;
}

// A sample is a set of files that reference each other: writing one into a folder that already holds
// files would mix two samples (or replace a rig's examples), so only --force allows it.
void check_output_folder(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw FileError("synth -o: the output folder is empty; give a folder name");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st)) throw FileError("synth -o " + dir + ": is not a folder; give a new or empty folder");
  fs::directory_iterator it(dir, ec);
  if (ec) throw FileError("synth -o " + dir + ": cannot list the folder (" + ec.message() + ")");
  if (it == fs::directory_iterator() || force) return;
  throw FileError("synth -o " + dir + ": the folder is not empty (it holds " + it->path().filename().string() +
                  ", ...); give a new or empty folder, or --force to write the sample over its files");
}

// The closing lines of every synth source: the two manifests and the examples beside them.
void log_manifests(const GlobalArgs& global, const std::string& d, const std::string& manifest_note, int examples, int heldout) {
  log_line(global,
           "wrote " + d + "/manifest.json" + manifest_note + " and " + std::to_string(examples) + " examples in " + d + "/examples/");
  log_line(global, "wrote " + d + "/heldout.json and " + std::to_string(heldout) + " held-out examples in " + d + "/heldout/");
}

// The sample limbs and MakeHuman also write the parent-joint held-out set.
void log_parent_heldout(const GlobalArgs& global, const std::string& d, int heldout_parent) {
  log_line(global, "wrote " + d + "/heldout_parent.json (+ heldout_parent_30.json, heldout_parent_60.json) and " +
                       std::to_string(heldout_parent) + " examples with the parent joint turned 30/60 deg beyond rest in " + d +
                       "/heldout_parent/");
}

int run_from_rig(const GlobalArgs& global, const SynthArgs& args) {
  if (args.rings || args.segments) return report_error("synth --from: --rings and --segments apply only to the sample limbs", 2);
  synth::RigSynthOptions o;
  o.rig = args.from;
  o.joint = args.joint;
  o.mesh = args.mesh;
  o.angles = args.angles;
  o.torques = args.torques;
  o.max_angle_deg = args.max_angle;
  const synth::RigSynthResult r = synth::write_rig_samples(args.output_dir, o);
  for (const auto& w : r.warnings) warn(w);
  const std::string& d = r.dir;
  log_line(global, "rig " + args.from + ": mesh node " + r.mesh_label + ", " + std::to_string(r.vertices) + " vertices (" +
                       std::to_string(r.welded) + " welded), " + std::to_string(r.triangles) + " triangles");
  if (r.joint_chosen)
    log_line(global, "no --joint given: chose joint " + r.joint_label + " (node " + std::to_string(r.joint_node) + "): " + r.choice_reason);
  char line[256];
  std::snprintf(line, sizeof line, "muscle on bone %s -> %s (length %.4g), %zu vertices over it; flexion 0..%g deg about %s",
                r.parent_label.c_str(), r.joint_label.c_str(), r.bone_length, r.muscle_vertices, r.flex_max_deg, fmt_vec(r.axis).c_str());
  log_line(global, line);
  log_line(global, "muscle side " + fmt_vec(r.side) + ": " + r.side_reason);
  if (r.range_reduced)
    log_line(global, "the skin folds over itself beyond " + std::to_string(int(std::lround(r.flex_max_deg))) +
                         " deg of flexion, so the range stops there");
  if (r.footprint_stretched)
    log_line(global,
             "the mesh has too few vertices over the belly, so its skin footprint spans the bone from a quarter of its length to past the "
             "joint");
  std::snprintf(line, sizeof line, "largest muscle offset %.4g (%.2f%% of the bone)", r.max_offset, 100.0 * r.max_offset / r.bone_length);
  log_line(global, line);
  log_manifests(global, d, " (rig \"" + r.rig_reference + "\")", r.examples, r.heldout);
  return 0;
}

// `synth makehuman --data DIR`: the MakeHuman body and game-engine rig, right-elbow examples.
int run_makehuman(const GlobalArgs& global, const SynthArgs& args) {
  if (args.rings || args.segments || !args.joint.empty() || !args.mesh.empty() || args.max_angle != 0)
    return report_error("synth makehuman: only --data, --angles and --torques apply", 2);
  if (args.data.empty()) return report_error("synth makehuman: give the MakeHuman_MPFB2 data folder with --data", 2);
  synth::MakehumanOptions o;
  o.data = args.data;
  o.angles = args.angles;
  o.torques = args.torques;
  const synth::MakehumanResult r = synth::write_makehuman_sample(args.output_dir, o);
  const std::string& d = r.dir;
  char line[256];
  std::snprintf(line, sizeof line, "wrote %s/rig.glb (%d vertices, %d triangles, %d joints, up to %d influences)", d.c_str(), r.vertices,
                r.triangles, r.joints, r.max_influences);
  log_line(global, line);
  std::snprintf(line, sizeof line,
                "muscle target: %d body vertices, up to %.1f mm; rest elbow flexion %.1f deg; largest skin change %.1f mm",
                r.target_vertices, 1e3 * r.target_max_offset, r.rest_flexion_deg, 1e3 * r.max_skin_change);
  log_line(global, line);
  log_manifests(global, d, "", r.examples, r.heldout);
  log_parent_heldout(global, d, r.heldout_parent);
  return 0;
}

// `synth makehuman --body --data DIR`: the whole body, eight torque channels in every example.
int run_makehuman_body(const GlobalArgs& global, const SynthArgs& args) {
  if (args.rings || args.segments || !args.joint.empty() || !args.mesh.empty() || args.max_angle != 0 || args.angles || args.torques)
    return report_error("synth makehuman --body: only --data applies", 2);
  if (args.data.empty()) return report_error("synth makehuman --body: give the MakeHuman_MPFB2 data folder with --data", 2);
  synth::MakehumanBodyOptions o;
  o.data = args.data;
  const synth::MakehumanBodyResult r = synth::write_makehuman_body_sample(args.output_dir, o);
  const std::string& d = r.dir;
  char line[512];
  std::snprintf(line, sizeof line, "wrote %s/rig.glb (%d vertices, %d triangles, %d joints, up to %d influences)", d.c_str(), r.vertices,
                r.triangles, r.joints, r.max_influences);
  log_line(global, line);
  for (const auto& c : r.channels) {
    std::string targets;
    for (const auto& t : c.targets) {
      std::snprintf(line, sizeof line, "%s%s (%d vertices, up to %.1f mm)", targets.empty() ? "" : " + ", t.file.c_str(), t.vertices,
                    1e3 * t.max_offset);
      targets += line;
    }
    std::snprintf(line, sizeof line, "channel %s: %s %g..%g deg (rest %.1f), torque %g..%g N*m; %d vertices: %s", c.joint.c_str(),
                  c.motion.c_str(), c.angle_min_deg, c.angle_max_deg, c.rest_angle_deg, c.torque_min, c.torque_max, c.region_vertices,
                  targets.c_str());
    log_line(global, line);
  }
  for (const auto& ov : r.overlaps)
    log_line(global, "overlap " + ov.a + " / " + ov.b + ": " + std::to_string(ov.vertices) + " vertices in both regions");
  std::snprintf(line, sizeof line,
                "design: max |corr| between channels' torques %.3f (training), %.3f (held-out); over all angle and torque columns %.3f; "
                "largest skin change %.1f mm",
                r.max_torque_correlation, r.max_heldout_torque_correlation, r.max_design_correlation, 1e3 * r.max_skin_change);
  log_line(global, line);
  log_manifests(global, d, " (" + std::to_string(r.channels.size()) + " torque channels)", r.examples, r.heldout);
  return 0;
}

// A size below what the generator can build is a bad option (exit 2, before any file is written),
// not bad input; 0 keeps the sample's default.
int check_limb_sizes(const SynthArgs& args) {
  const struct {
    const char* flag;
    int value, minimum;
  } sizes[] = {{"--rings", args.rings, 4}, {"--segments", args.segments, 6}, {"--angles", args.angles, 2}, {"--torques", args.torques, 2}};
  for (const auto& s : sizes)
    if (s.value != 0 && s.value < s.minimum)
      return report_error("synth " + args.what + ": " + s.flag + " " + std::to_string(s.value) + " is too small; give at least " +
                              std::to_string(s.minimum) + ", or 0 for the sample's default",
                          2);
  return 0;
}

// `synth arm|leg|twist`: the sample limb's rig and examples (the options are checked by run_synth).
int run_limb(const GlobalArgs& global, const SynthArgs& args) {
  if (const int rc = check_limb_sizes(args)) return rc;
  synth::SynthOptions options;
  options.rings = args.rings;
  options.segments = args.segments;
  options.angles = args.angles;
  options.torques = args.torques;
  const synth::SynthResult r = args.what == "twist" ? synth::write_twist_samples(args.output_dir, options)
                                                    : synth::write_limb_samples(synth::parse_limb(args.what), args.output_dir, options);
  const std::string& d = r.dir;
  log_line(global, "wrote " + d + "/rig.glb (" + std::to_string(r.vertices) + " vertices, " + std::to_string(r.triangles) + " triangles)");
  log_manifests(global, d, "", r.examples, r.heldout);
  log_parent_heldout(global, d, r.heldout_parent);
  return 0;
}

}  // namespace

int run_synth(const GlobalArgs& global, const SynthArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  try {
    int rc = 0;
    check_output_folder(args.output_dir, args.force);
    if (args.what == "makehuman") {
      if (!args.from.empty()) return report_error("synth: give either makehuman or --from RIG, not both", 2);
      rc = args.body ? run_makehuman_body(global, args) : run_makehuman(global, args);
    } else if (!args.from.empty()) {
      if (!args.what.empty()) return report_error("synth: give either a limb (arm, leg, twist) or --from RIG, not both", 2);
      if (args.body) return report_error("synth: --body applies only to makehuman", 2);
      rc = run_from_rig(global, args);
    } else {
      if (args.what.empty()) return report_error("synth: name a limb (arm, leg or twist) or give --from RIG", 2);
      if (!args.joint.empty() || !args.mesh.empty() || args.max_angle != 0)
        return report_error("synth: --joint, --mesh and --max-angle need --from RIG", 2);
      if (!args.data.empty()) return report_error("synth: --data applies only to makehuman", 2);
      if (args.body) return report_error("synth: --body applies only to makehuman", 2);
      rc = run_limb(global, args);
    }
    if (global.verbose) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "synth: %.3f s\n", s);
    }
    return rc;
  } catch (const Error& e) {
    return report_failure(e);
  } catch (const std::exception& e) {
    return report_error("synth -o " + args.output_dir + ": " + describe_unexpected(e), 2);
  }
}

}  // namespace tsk::cli
