// `torqueskin torque`: a clip of a fitted asset sampled at a fixed rate (sample_clip, glTF
// interpolation), the torque channel's joint's moment by inverse dynamics of the chain it drives,
// written back as that clip's torque track (docs/dynamics.md, "The torque command").
#include <torqueskin/animation.h>
#include <torqueskin/dynamics.h>
#include <torqueskin/output_safety.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dynamics/number_text.h"
#include "dynamics/torque_track_writer.h"
#include "io/asset_document.h"

namespace tsk {

namespace {

using dynamics::number_text;

constexpr double kSmoothingHalfSpan = 1.0 / 15.0;  // s: the derivative fit's half-window

struct Channel {
  int index = -1;  // −1: layout version 1 (`torque`), else the index in `torques`
  int node = -1;
  double min = 0, max = 0;
  std::string unit;
};

std::string channel_names(const FittedAsset& a) {
  std::string out;
  for (const TorqueChannel& c : a.model.channels) out += (out.empty() ? "" : ", ") + a.skeleton.label(c.node);
  return out;
}

Channel pick_channel(const FittedAsset& a, const std::string& wanted) {
  const TorqueModel& m = a.model;
  const int wanted_node = wanted.empty() ? -1 : a.skeleton.find(wanted);
  if (!wanted.empty() && wanted_node < 0)
    throw FileError(a.file + ": --channel '" + wanted + "' is not a node of the asset; its torque channels: " +
                    (m.several_channels() ? channel_names(a) : a.skeleton.label(m.torque_node)));
  if (!m.several_channels()) {
    if (wanted_node >= 0 && wanted_node != m.torque_node)
      throw FileError(a.file + ": --channel '" + wanted + "' has no torque channel; the model's only channel is on " +
                      a.skeleton.label(m.torque_node));
    return {-1, m.torque_node, m.torque_min, m.torque_max, m.torque_unit};
  }
  if (wanted.empty())
    throw FileError(a.file + ": the model has " + std::to_string(m.channels.size()) + " torque channels (" + channel_names(a) +
                    "); pick one with --channel JOINT");
  for (size_t k = 0; k < m.channels.size(); ++k)
    if (m.channels[k].node == wanted_node) {
      const TorqueChannel& c = m.channels[k];
      return {static_cast<int>(k), c.node, c.min, c.max, c.unit};
    }
  throw FileError(a.file + ": --channel '" + wanted + "' has no torque channel; the model's channels: " + channel_names(a));
}

// A clip that leaves the joint at rest has nothing to compute a torque from (it would be silently static).
void check_clip_rotates(const AssetDocument& doc, const FittedAsset& a, size_t clip, const std::string& clip_name, int node) {
  const ojson& anim = doc.json["animations"][clip];
  if (anim.contains("channels") && anim["channels"].is_array())
    for (const auto& c : anim["channels"]) {
      if (!c.is_object() || !c.contains("target") || !c["target"].is_object()) continue;
      const ojson& t = c["target"];
      if (t.contains("node") && t["node"].is_number_integer() && t["node"].get<long long>() == node &&
          t.value("path", std::string()) == "rotation")
        return;
    }
  throw Error(a.file + ": /animations/" + std::to_string(clip) + ": clip '" + clip_name +
              "' has no rotation channel for the torque joint " + a.skeleton.label(node) + " (node " + std::to_string(node) +
              "); add one (the joint's motion is what the torque is computed from) or pick another clip with --animation");
}

std::string chain_labels(const Skeleton& s, int root) {
  std::string out;
  for (const int n : s.order) {
    int p = n;
    for (size_t steps = 0; p >= 0 && p != root && steps <= s.size(); ++steps) p = s.parent[p];
    if (p == root) out += (out.empty() ? "" : ", ") + s.label(n);
  }
  return out;
}

std::vector<Payload> resolve_payloads(const FittedAsset& a, const std::vector<PayloadSpec>& specs, int torque_node) {
  std::vector<Payload> out;
  for (const PayloadSpec& p : specs) {
    const int node = a.skeleton.find(p.joint);
    bool in_chain = false;
    for (int q = node, steps = 0; q >= 0 && steps <= static_cast<int>(a.skeleton.size()); q = a.skeleton.parent[q], ++steps)
      in_chain = in_chain || q == torque_node;
    if (node < 0 || !in_chain)
      throw FileError(a.file + ": payload joint '" + p.joint + "' " + (node < 0 ? "is not a node of the skeleton" : "is not in the chain") +
                      "; the torque joint " + a.skeleton.label(torque_node) + " drives " + chain_labels(a.skeleton, torque_node) +
                      ": hold the payload at one of those (--payload MASS@JOINT)");
    out.push_back({p.mass, node});
  }
  return out;
}

void check_numbers(const ClipTorqueOptions& o) {
  if (!std::isfinite(o.density) || !(o.density > 0.0))
    throw FileError("--density " + number_text(o.density) + ": needs a positive finite density in kg/m^3 (muscle: 1060)");
  for (const PayloadSpec& p : o.payloads)
    if (!std::isfinite(p.mass) || !(p.mass > 0.0))
      throw FileError("--payload " + number_text(p.mass) + "@" + p.joint + ": needs a positive finite mass in kg");
  if (!std::isfinite(o.rate) || !(o.rate > 0.0) || o.rate > 10000.0)
    throw FileError("sampling rate " + number_text(o.rate) + " fps: needs a finite rate in (0, 10000]");
}

}  // namespace

ClipTorqueReport write_clip_torque(const std::string& model_path, const std::string& output, const ClipTorqueOptions& options) {
  check_numbers(options);
  const FittedAsset asset = load_fitted_asset(model_path, {options.node});
  ClipTorqueReport r;
  r.warnings = asset.warnings;
  const Channel ch = pick_channel(asset, options.channel);
  if (ch.unit != "N*m" && ch.unit != "N.m" && ch.unit != "Nm" && ch.unit != "N·m")
    throw Error(asset.file + ": the torque channel on " + asset.skeleton.label(ch.node) + " is in '" + ch.unit +
                "'; inverse dynamics gives N*m: refit the model with the manifest's torque unit \"N*m\"");
  r.channel_joint = asset.skeleton.label(ch.node);
  r.unit = ch.unit;
  r.min = ch.min;
  r.max = ch.max;
  const size_t clip = find_clip(asset, options.clip);
  const ClipInfo info = list_clips(asset)[clip];
  r.clip = info.name;
  r.start = info.start;
  r.end = info.end;
  AssetDocument doc = load_asset_document(model_path);
  check_clip_rotates(doc, asset, clip, info.name, ch.node);
  if (!(info.end > info.start))
    throw Error(asset.file + ": /animations/" + std::to_string(clip) + ": clip '" + info.name + "' lasts " +
                number_text(info.end - info.start) + " s; a torque from motion needs a clip with key times spanning some time");
  const std::vector<Payload> payloads = resolve_payloads(asset, options.payloads, ch.node);
  check_output_against_inputs(output);

  const auto t0 = std::chrono::steady_clock::now();
  const std::string mesh = asset.file + ": mesh " + asset.skeleton.label(asset.model.mesh_node);
  const MassProperties masses = mass_properties(welded_rest_surface(asset), options.density, mesh);
  // Fixed rate over the clip's range: the first and last key exactly, evenly between them.
  const auto frames = static_cast<size_t>(std::max<long long>(3, std::llround((info.end - info.start) * options.rate) + 1));
  Motion motion;
  motion.times.resize(frames);
  motion.locals.resize(frames);
  for (size_t k = 0; k < frames; ++k) {
    const double t =
        k + 1 == frames ? info.end : info.start + (info.end - info.start) * static_cast<double>(k) / static_cast<double>(frames - 1);
    motion.times[k] = t;
    motion.locals[k] = sample_clip(asset, clip, t).locals;
  }
  // The smoothing window spans the same time at every rate (2 frames either side at 30 fps): sampled
  // faster than a LINEAR clip's keys, a narrower window would differentiate the kinks at the keys.
  DynamicsOptions dyn;
  dyn.smoothing_half_width = std::max(2, static_cast<int>(std::lround(options.rate * kSmoothingHalfSpan)));
  const JointTorque jt = joint_torque(asset.skeleton, asset.geometry.joints, masses, ch.node, payloads, motion, dyn);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& w : jt.warnings) r.warnings.push_back(asset.file + ": clip '" + info.name + "': " + w);
  const std::vector<bool> in_chain = [&] {
    std::vector<bool> in(asset.skeleton.size(), false);
    for (size_t n = 0; n < in.size(); ++n)
      for (int q = static_cast<int>(n), steps = 0; q >= 0 && steps <= static_cast<int>(in.size()); q = asset.skeleton.parent[q], ++steps)
        in[n] = in[n] || q == ch.node;
    return in;
  }();
  r.closed_volume = masses.closed_volume;
  for (const SegmentMass& seg : masses.segments) r.segments_volume += seg.volume;
  for (size_t s = 0; s < masses.segments.size(); ++s)
    if (in_chain[asset.geometry.joints[s]]) r.chain_mass += masses.segments[s].mass;

  std::vector<double> values(frames);
  double sum = 0.0;
  for (size_t k = 0; k < frames; ++k) {
    const double tau = jt.torque[k];
    if (!std::isfinite(tau))
      throw Error(asset.file + ": clip '" + info.name + "': the torque at " + number_text(motion.times[k]) +
                  " s is not finite; check the clip's transforms");
    sum += tau;
    r.peak = k == 0 ? tau : std::max(r.peak, tau);
    r.lowest = k == 0 ? tau : std::min(r.lowest, tau);
    values[k] = std::min(std::max(tau, ch.min), ch.max);
    r.clamped += values[k] != tau ? 1 : 0;
  }
  r.mean = sum / static_cast<double>(frames);
  r.frames = frames;
  if (r.clamped > 0)
    r.warnings.push_back(std::to_string(r.clamped) + " of " + std::to_string(frames) + " frames of clip '" + info.name +
                         "' were clamped to the channel's range [" + number_text(ch.min) + ", " + number_text(ch.max) + "] " + ch.unit +
                         " (the model is fitted only there); the report gives the unclamped torque");
  r.replaced = dynamics::write_torque_track(doc, asset.file, clip, dynamics::torque_value_pointer(asset.model.mesh_node, ch.index),
                                            motion.times, values);
  save_asset_document(std::move(doc), output);
  return r;
}

}  // namespace tsk
