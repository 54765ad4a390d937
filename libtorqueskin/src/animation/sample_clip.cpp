// list_clips, find_clip, sample_clip (<torqueskin/animation.h>) over the clips the loader read.
#include <torqueskin/animation.h>

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>

#include "animation/clip.h"
#include "io/gltf_document.h"

namespace tsk {

namespace {

const std::vector<Clip>& clips_of(const FittedAsset& asset) {
  static const std::vector<Clip> none;
  return asset.document ? asset.document->clips : none;
}

std::string clip_list(const std::vector<Clip>& clips) {
  std::string s;
  for (size_t i = 0; i < clips.size(); ++i)
    s += (s.empty() ? "" : ", ") + (clips[i].name.empty() ? std::string("(unnamed)") : "'" + clips[i].name + "'") + " (" +
         std::to_string(i) + ")";
  return s;
}

// The node's stored translation, rotation (x y z w) and scale: what an un-animated property keeps.
void stored_trs(const tinygltf::Node& n, double* t, double* r, double* s) {
  for (int c = 0; c < 3; ++c) {
    t[c] = n.translation.size() == 3 ? n.translation[c] : 0.0;
    s[c] = n.scale.size() == 3 ? n.scale[c] : 1.0;
  }
  for (int c = 0; c < 4; ++c) r[c] = n.rotation.size() == 4 ? n.rotation[c] : (c == 3 ? 1.0 : 0.0);
}

// glTF's local transform T · R · S.
Mat4 compose_trs(const double* t, const double* r, const double* s) {
  Mat4 m = Mat4::Identity();
  const Quat q = Quat(r[3], r[0], r[1], r[2]).normalized();
  m.block<3, 3>(0, 0) = q.toRotationMatrix() * Vec3(s[0], s[1], s[2]).asDiagonal();
  m.block<3, 1>(0, 3) = Vec3(t[0], t[1], t[2]);
  return m;
}

double channel_rest_torque(const TorqueModel& m, size_t k) {
  if (m.several_channels()) return m.channels[k].value ? *m.channels[k].value : m.channels[k].min;
  return m.torque_value ? *m.torque_value : m.torque_min;
}

}  // namespace

std::vector<ClipInfo> list_clips(const FittedAsset& asset) {
  const std::vector<Clip>& clips = clips_of(asset);
  std::vector<ClipInfo> out;
  for (size_t i = 0; i < clips.size(); ++i) out.push_back({clips[i].name, i, clips[i].start, clips[i].end});
  return out;
}

size_t find_clip(const FittedAsset& asset, const std::string& key) {
  const std::vector<Clip>& clips = clips_of(asset);
  for (size_t i = 0; i < clips.size(); ++i)
    if (!key.empty() && clips[i].name == key) return i;
  if (!key.empty() && key.size() < 10 && key.find_first_not_of("0123456789") == std::string::npos) {
    const size_t i = std::stoul(key);
    if (i < clips.size()) return i;
  }
  if (clips.empty()) throw Error(asset.file + ": has no animations, so there is no clip '" + key + "'; add one, or pose it with --pose");
  throw Error(asset.file + ": no animation is named '" + key + "' (nor has that index); its clips are " + clip_list(clips));
}

ClipSample sample_clip(const FittedAsset& asset, size_t clip, double time) {
  const std::vector<Clip>& clips = clips_of(asset);
  if (clip >= clips.size())
    throw Error(asset.file + ": clip " + std::to_string(clip) + " does not exist (the asset has " + std::to_string(clips.size()) +
                " animations" + (clips.empty() ? "" : ": " + clip_list(clips)) + ")");
  if (!std::isfinite(time)) throw Error(asset.file + ": the time to sample a clip at must be a finite number of seconds");
  const Clip& c = clips[clip];
  const double t = std::clamp(time, c.start, c.end);
  const TorqueModel& m = asset.model;
  ClipSample out;
  out.locals = asset.skeleton.rest_local;
  out.torques.resize(m.channel_count());
  out.torque_animated.assign(m.channel_count(), false);
  for (size_t k = 0; k < out.torques.size(); ++k) out.torques[k] = channel_rest_torque(m, k);
  // Each animated node: its stored TRS with the animated properties replaced, composed once.
  struct NodeTrs {
    int node;
    double t[3], r[4], s[3];
  };
  std::vector<NodeTrs> nodes;
  const auto& gltf_nodes = asset.document->model.nodes;
  for (const Track& track : c.tracks) {
    if (track.target == TrackTarget::Weights) continue;  // another node's morph weights: not the model's shape
    if (track.target == TrackTarget::Torque) {
      double v = 0.0;
      interpolate_keys(track.times, track.values, 1, track.interpolation, false, t, &v);
      out.torques[static_cast<size_t>(track.channel)] = v;
      out.torque_animated[static_cast<size_t>(track.channel)] = true;
      continue;
    }
    auto it = std::find_if(nodes.begin(), nodes.end(), [&](const NodeTrs& n) { return n.node == track.node; });
    if (it == nodes.end()) {
      nodes.push_back({track.node, {}, {}, {}});
      it = nodes.end() - 1;
      stored_trs(gltf_nodes[static_cast<size_t>(track.node)], it->t, it->r, it->s);
    }
    double* dst = track.target == TrackTarget::Translation ? it->t : track.target == TrackTarget::Rotation ? it->r : it->s;
    interpolate_keys(track.times, track.values, track.components, track.interpolation, track.target == TrackTarget::Rotation, t, dst);
  }
  for (const NodeTrs& n : nodes) {
    const Mat4 local = compose_trs(n.t, n.r, n.s);
    if (!local.allFinite())
      throw Error(asset.file + ": clip " + std::to_string(clip) + " gives node " + std::to_string(n.node) +
                  " a transform that is not finite at " + std::to_string(t) + " s; fix the animation's keys");
    out.locals[static_cast<size_t>(n.node)] = local;
  }
  return out;
}

}  // namespace tsk
