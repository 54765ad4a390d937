#include "animation/clip_reader.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <set>
#include <tuple>

#include "animation/animation_pointer.h"
#include "issues/json_props.h"

namespace tsk {

namespace {

using lint::json;
using lint::pointer_join;

constexpr int kFloat = 5126;
constexpr const char* kExtension = "TSK_torque_skinning";

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// A node's JSON object, or nullptr.
const json* node_json(const json& root, int64_t node) {
  const auto it = root.find("nodes");
  if (it == root.end() || !it->is_array() || node < 0 || node >= static_cast<int64_t>(it->size())) return nullptr;
  const json& n = (*it)[static_cast<size_t>(node)];
  return n.is_object() ? &n : nullptr;
}

bool carries_extension(const json& node) {
  const auto e = node.find("extensions");
  return e != node.end() && e->is_object() && e->contains(kExtension);
}

// What one channel animates, once its target has been resolved.
struct Target {
  TrackTarget what;
  int node;
  int channel;
};

class ClipReader {
 public:
  ClipReader(const json& root, const ClipModelTarget& t, const KeyframeData& d, IssueSink& s)
      : root_(root), target_(t), data_(d), sink_(s), props_(s) {}

  std::vector<Clip> read() {
    std::vector<Clip> clips;
    const auto it = root_.find("animations");
    if (it == root_.end()) return clips;
    if (!it->is_array()) {
      sink_.add("TSK_ANIMATION_CHANNEL_INVALID", "/animations", "animations must be an array.");
      return clips;
    }
    for (size_t i = 0; i < it->size(); ++i) clips.push_back(read_clip((*it)[i], i));
    if (uses_pointer_) check_declaration();
    return clips;
  }

 private:
  Clip read_clip(const json& a, size_t index) {
    Clip clip;
    const std::string ap = pointer_join("/animations", index);
    if (!a.is_object()) {
      sink_.add("TSK_ANIMATION_CHANNEL_INVALID", ap, "An animation must be an object.");
      return clip;
    }
    if (a.contains("name") && a["name"].is_string()) clip.name = a["name"].get<std::string>();
    label_ = clip.name.empty() ? "Clip #" + std::to_string(index) : "Clip '" + clip.name + "'";
    const json* channels = props_.array(a, ap, "channels", true);
    const json* samplers = props_.array(a, ap, "samplers", true);
    if (!channels || !samplers) return clip;
    std::set<std::tuple<int, int, int>> seen;  // (what, node, channel): one channel per animated property
    bool first = true;
    for (size_t j = 0; j < channels->size(); ++j) {
      const std::string cp = pointer_join(pointer_join(ap, "channels"), j);
      Target t;
      if (!resolve_target((*channels)[j], cp, t)) continue;
      if (!seen.insert({static_cast<int>(t.what), t.node, t.channel}).second) {
        sink_.add("TSK_ANIMATION_CHANNEL_DUPLICATE", cp,
                  label_ + " animates " + what_name(t) + " in two channels; glTF allows one channel per node and property.");
        continue;
      }
      int64_t s = -1;
      if (!props_.index((*channels)[j], cp, "sampler", true, samplers->size(), s)) continue;
      Track track;
      track.target = t.what;
      track.node = t.node;
      track.channel = t.channel;
      if (!read_sampler((*samplers)[static_cast<size_t>(s)], pointer_join(pointer_join(ap, "samplers"), static_cast<size_t>(s)), cp, track))
        continue;
      clip.start = first ? track.times.front() : std::min(clip.start, track.times.front());
      clip.end = first ? track.times.back() : std::max(clip.end, track.times.back());
      first = false;
      clip.tracks.push_back(std::move(track));
    }
    return clip;
  }

  // KHR_animation_pointer belongs in extensionsUsed and never in extensionsRequired: a viewer
  // without it must still load the asset and play the joints (a warning: the clip itself is fine).
  void check_declaration() {
    auto lists = [&](const char* key) {
      const auto l = root_.find(key);
      if (l == root_.end() || !l->is_array()) return false;
      return std::any_of(l->begin(), l->end(),
                         [](const json& v) { return v.is_string() && v.get<std::string>() == "KHR_animation_pointer"; });
    };
    if (!lists("extensionsUsed"))
      sink_.add("TSK_ANIMATION_POINTER_DECLARATION", "/extensionsUsed",
                "Channels use KHR_animation_pointer, but extensionsUsed does not list it.");
    if (lists("extensionsRequired"))
      sink_.add("TSK_ANIMATION_POINTER_DECLARATION", "/extensionsRequired",
                "extensionsRequired lists KHR_animation_pointer: viewers without it would refuse the whole asset instead of "
                "playing the joints.");
  }

  std::string what_name(const Target& t) const {
    switch (t.what) {
      case TrackTarget::Translation: return "the translation of node " + std::to_string(t.node);
      case TrackTarget::Rotation: return "the rotation of node " + std::to_string(t.node);
      case TrackTarget::Scale: return "the scale of node " + std::to_string(t.node);
      case TrackTarget::Weights: return "the morph weights of node " + std::to_string(t.node);
      case TrackTarget::Torque: return "the torque of channel " + std::to_string(t.channel);
    }
    return "a property";
  }

  // The channel's target: a node TRS/weights path, or a KHR_animation_pointer one. False when the
  // channel is wrong (reported) or animates something torqueskin does not evaluate (skipped).
  bool resolve_target(const json& c, const std::string& cp, Target& t) {
    if (!c.is_object()) {
      sink_.add("TSK_ANIMATION_CHANNEL_INVALID", cp, label_ + ": a channel must be an object.");
      return false;
    }
    const json* target = props_.object(c, cp, "target", true);
    if (!target) return false;
    const std::string tp = pointer_join(cp, "target");
    std::string path;
    if (!props_.string(*target, tp, "path", true, path)) return false;
    if (path == "pointer") uses_pointer_ = true;
    if (path != "pointer") {
      if (path != "translation" && path != "rotation" && path != "scale" && path != "weights") return false;  // not a glTF path
      const auto nodes = root_.find("nodes");
      const size_t node_count = nodes != root_.end() && nodes->is_array() ? nodes->size() : 0;
      int64_t node = -1;
      if (!target->contains("node")) return false;  // glTF lets an extension define the target; none of ours does
      if (!props_.index(*target, tp, "node", true, node_count, node)) return false;
      return node_target(path == "translation" ? PointerKind::NodeTranslation
                         : path == "rotation"  ? PointerKind::NodeRotation
                         : path == "scale"     ? PointerKind::NodeScale
                                               : PointerKind::NodeWeights,
                         node, cp, pointer_join(tp, "node"), t);
    }
    const json* ext = target->contains("extensions") && (*target)["extensions"].is_object() ? &(*target)["extensions"] : nullptr;
    const auto kp = ext ? ext->find("KHR_animation_pointer") : json::const_iterator();
    if (!ext || kp == ext->end() || !kp->is_object() || !kp->contains("pointer") || !(*kp)["pointer"].is_string()) {
      sink_.add("TSK_ANIMATION_POINTER_TARGET", tp,
                label_ + ": a channel with path \"pointer\" needs target.extensions.KHR_animation_pointer.pointer (a string).");
      return false;
    }
    const std::string pp = pointer_join(pointer_join(pointer_join(tp, "extensions"), "KHR_animation_pointer"), "pointer");
    const std::string pointer = (*kp)["pointer"].get<std::string>();
    const AnimationPointer parsed = parse_animation_pointer(pointer);
    auto refuse = [&](const std::string& why) {
      sink_.add("TSK_ANIMATION_POINTER_TARGET", pp, label_ + ": pointer '" + pointer + "' " + why + ".");
      return false;
    };
    switch (parsed.kind) {
      case PointerKind::Malformed: return refuse(parsed.problem);
      case PointerKind::Other: return false;
      case PointerKind::MeshWeights:
        if (parsed.index == target_.mesh) {
          sink_.add("TSK_ANIMATION_MORPH_WEIGHTS", pp, morph_message("the default morph weights of mesh " + std::to_string(parsed.index)));
        }
        return false;
      case PointerKind::NodeTranslation:
      case PointerKind::NodeRotation:
      case PointerKind::NodeScale:
      case PointerKind::NodeWeights:
        if (!node_json(root_, parsed.index)) return refuse("names node " + std::to_string(parsed.index) + ", which does not exist");
        return node_target(parsed.kind, static_cast<int>(parsed.index), cp, pp, t);
      case PointerKind::Torque: break;
    }
    const json* node = node_json(root_, parsed.index);
    if (!node) return refuse("names node " + std::to_string(parsed.index) + ", which does not exist");
    if (!carries_extension(*node)) return refuse("names node " + std::to_string(parsed.index) + ", which does not carry " + kExtension);
    if (parsed.index != target_.node) return false;  // another node's model: not the one loaded
    const size_t count = target_.ranges.size();
    if (target_.several_channels && parsed.channel < 0)
      return refuse(
          "has the one-channel form .../torque/value, but the model has layout version 2 (several channels): use .../torques/K/value");
    if (!target_.several_channels && parsed.channel >= 0)
      return refuse("has the several-channel form .../torques/K/value, but the model has layout version 1: use .../torque/value");
    if (parsed.channel >= static_cast<long long>(count))
      return refuse("names torque channel " + std::to_string(parsed.channel) + ", which does not exist (the model has " +
                    std::to_string(count) + ")");
    t = {TrackTarget::Torque, target_.node, parsed.channel < 0 ? 0 : static_cast<int>(parsed.channel)};
    return true;
  }

  std::string morph_message(const std::string& what) const {
    return label_ + " animates " + what +
           ", which the fitted rest shape was computed from: the model's gradients would no longer match the mesh. "
           "Bake the morph weights into the mesh and fit again, or remove the weights track";
  }

  bool node_target(PointerKind kind, int64_t node, const std::string& cp, const std::string& where, Target& t) {
    const json* n = node_json(root_, node);
    if (!n) {
      sink_.add("TSK_ANIMATION_CHANNEL_INVALID", where, label_ + ": node " + std::to_string(node) + " does not exist.");
      return false;
    }
    if (kind == PointerKind::NodeWeights) {
      if (node == target_.node) {
        sink_.add("TSK_ANIMATION_MORPH_WEIGHTS", cp, morph_message("the morph weights of node " + std::to_string(node)) + ".");
        return false;
      }
      t = {TrackTarget::Weights, static_cast<int>(node), -1};
      return true;
    }
    if (n->contains("matrix")) {
      sink_.add("TSK_ANIMATION_MATRIX_NODE", cp,
                label_ + " animates node " + std::to_string(node) +
                    ", which is given by `matrix`; glTF allows animating only nodes given by translation/rotation/scale.");
      return false;
    }
    t = {kind == PointerKind::NodeTranslation ? TrackTarget::Translation
         : kind == PointerKind::NodeRotation  ? TrackTarget::Rotation
                                              : TrackTarget::Scale,
         static_cast<int>(node), -1};
    return true;
  }

  // The sampler's key times and values into `track`, each shape and number checked first.
  bool read_sampler(const json& s, const std::string& sp, const std::string& cp, Track& track) {
    if (!s.is_object()) {
      sink_.add("TSK_ANIMATION_SAMPLER_INVALID", sp, label_ + ": a sampler must be an object.");
      return false;
    }
    std::string mode = "LINEAR";
    if (s.contains("interpolation") && !props_.string(s, sp, "interpolation", false, mode)) return false;
    if (!interpolation_from_name(mode, track.interpolation)) {
      sink_.add("TSK_ANIMATION_SAMPLER_INVALID", pointer_join(sp, "interpolation"),
                label_ + ": interpolation \"" + mode + "\" is not STEP, LINEAR or CUBICSPLINE.");
      return false;
    }
    const bool cubic = track.interpolation == Interpolation::CubicSpline;
    int64_t input = -1, output = -1;
    const bool has_in = props_.integer(s, sp, "input", true, input), has_out = props_.integer(s, sp, "output", true, output);
    if (!has_in || !has_out) return false;
    const std::string ip = pointer_join(sp, "input"), op = pointer_join(sp, "output");
    KeyframeAccessor in, out;
    if (!data_.describe(input, in)) {
      sink_.add("TSK_ANIMATION_SAMPLER_INVALID", ip, label_ + ": accessor " + std::to_string(input) + " cannot be read.");
      return false;
    }
    if (in.component_type != kFloat || in.components != 1 || in.normalized) {
      sink_.add("TSK_ANIMATION_INPUT_INVALID", ip,
                label_ + ": the key times (accessor " + std::to_string(input) + ") must be FLOAT SCALAR.");
      return false;
    }
    // Zeros cannot increase: an input without a bufferView holds at most its substitutions + 1 keys.
    if (in.count == 0 || (cubic && in.count < 2) || (!in.has_view && in.count > in.sparse_count + 1) || in.sparse_count > in.count) {
      sink_.add("TSK_ANIMATION_INPUT_INVALID", ip,
                label_ + ": accessor " + std::to_string(input) + " holds " + std::to_string(in.count) + " key times" +
                    (cubic ? "; CUBICSPLINE needs at least 2" : "; a sampler needs at least 1 strictly increasing"));
      return false;
    }
    if (!data_.read(input, label_ + ", " + ip, track.times)) return false;
    for (size_t k = 0; k < track.times.size(); ++k) {
      if (!std::isfinite(track.times[k]) || (k > 0 && !(track.times[k] > track.times[k - 1]))) {
        sink_.add("TSK_ANIMATION_INPUT_INVALID", ip,
                  label_ + ": key time " + std::to_string(k) + " (" + number_text(track.times[k]) + " s, accessor " +
                      std::to_string(input) + ") is " + (std::isfinite(track.times[k]) ? "not later than the one before" : "not finite") +
                      "; key times must be finite and strictly increasing.");
        return false;
      }
    }
    if (!data_.describe(output, out)) {
      sink_.add("TSK_ANIMATION_SAMPLER_INVALID", op, label_ + ": accessor " + std::to_string(output) + " cannot be read.");
      return false;
    }
    if (!check_output_format(out, output, op, track)) return false;
    if (out.sparse_count > out.count) {  // more substitutions than elements: refused before anything is allocated for them
      sink_.add("TSK_ANIMATION_OUTPUT_INVALID", op,
                label_ + ": accessor " + std::to_string(output) + " substitutes " + std::to_string(out.sparse_count) + " of its " +
                    std::to_string(out.count) + " values.");
      return false;
    }
    const uint64_t per_key = cubic ? 3 : 1;
    const uint64_t keys = in.count * per_key;
    if (track.target == TrackTarget::Weights) {
      if (out.count == 0 || out.count % keys != 0) {
        sink_.add("TSK_ANIMATION_OUTPUT_INVALID", op,
                  label_ + ": accessor " + std::to_string(output) + " holds " + std::to_string(out.count) +
                      " weights, not a multiple of the " + std::to_string(keys) + " keys.");
        return false;
      }
      track.components = static_cast<int>(std::min<uint64_t>(out.count / keys, 1u << 16));
      if (out.count / keys > (1u << 16)) return false;
    } else if (out.count != keys) {
      sink_.add("TSK_ANIMATION_OUTPUT_INVALID", op,
                label_ + ": accessor " + std::to_string(output) + " holds " + std::to_string(out.count) + " values; " +
                    interpolation_name(track.interpolation) + " with " + std::to_string(in.count) + " key times needs " +
                    std::to_string(keys) + (cubic ? " (in-tangent, value, out-tangent per key)." : "."));
      return false;
    }
    if (!data_.read(output, label_ + ", " + op, track.values)) return false;
    return check_values(track, op, output, cp);
  }

  bool check_output_format(const KeyframeAccessor& out, int64_t output, const std::string& op, Track& track) {
    const bool is_float = out.component_type == kFloat && !out.normalized;
    const bool is_norm = out.normalized && out.component_type >= 5120 && out.component_type <= 5123;
    std::string need;
    switch (track.target) {
      case TrackTarget::Translation:
      case TrackTarget::Scale:
        track.components = 3;
        if (!is_float || out.components != 3) need = "FLOAT VEC3";
        break;
      case TrackTarget::Rotation:
        track.components = 4;
        if (!(is_float || is_norm) || out.components != 4) need = "VEC4 of FLOAT or normalized (UNSIGNED_)BYTE/SHORT";
        break;
      case TrackTarget::Weights:
        if (!(is_float || is_norm) || out.components != 1) need = "SCALAR of FLOAT or normalized (UNSIGNED_)BYTE/SHORT";
        break;
      case TrackTarget::Torque:
        track.components = 1;
        if (!is_float || out.components != 1) {
          sink_.add("TSK_ANIMATION_TORQUE_OUTPUT", op,
                    label_ + ": the torque values (accessor " + std::to_string(output) + ") must be FLOAT SCALAR, not normalized.");
          return false;
        }
        break;
    }
    if (need.empty()) return true;
    sink_.add("TSK_ANIMATION_OUTPUT_INVALID", op,
              label_ + ": accessor " + std::to_string(output) + " must be " + need + " for " + target_path(track) + ".");
    return false;
  }

  static const char* target_path(const Track& t) {
    switch (t.target) {
      case TrackTarget::Translation: return "translation";
      case TrackTarget::Rotation: return "rotation";
      case TrackTarget::Scale: return "scale";
      case TrackTarget::Weights: return "weights";
      case TrackTarget::Torque: return "the torque";
    }
    return "";
  }

  bool check_values(const Track& track, const std::string& op, int64_t output, const std::string& cp) {
    const size_t nc = static_cast<size_t>(track.components);
    const bool cubic = track.interpolation == Interpolation::CubicSpline;
    for (size_t i = 0; i < track.values.size(); ++i)
      if (!std::isfinite(track.values[i])) {
        sink_.add("TSK_ANIMATION_OUTPUT_INVALID", op,
                  label_ + ": value " + std::to_string(i / nc) + " of accessor " + std::to_string(output) + " is not finite.");
        return false;
      }
    const size_t keys = track.times.size();
    for (size_t k = 0; k < keys; ++k) {
      const double* v = track.values.data() + (cubic ? 3 * k + 1 : k) * nc;
      if (track.target == TrackTarget::Rotation && std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]) < 1e-6) {
        sink_.add("TSK_ANIMATION_OUTPUT_INVALID", op,
                  label_ + ": rotation key " + std::to_string(k) + " of accessor " + std::to_string(output) +
                      " is a zero quaternion, which is no rotation.");
        return false;
      }
      if (track.target == TrackTarget::Torque) {
        const auto [lo, hi] = target_.ranges[static_cast<size_t>(track.channel)];
        if (v[0] < lo || v[0] > hi) {
          sink_.add("TSK_ANIMATION_TORQUE_RANGE", op,
                    label_ + " (" + cp + "): torque key " + std::to_string(k) + " is " + number_text(v[0]) + ", outside channel " +
                        std::to_string(track.channel) + "'s range [" + number_text(lo) + ", " + number_text(hi) + "].");
          return false;
        }
      }
    }
    return true;
  }

  const json& root_;
  const ClipModelTarget& target_;
  const KeyframeData& data_;
  IssueSink& sink_;
  lint::Props props_;
  std::string label_;
  bool uses_pointer_ = false;
};

}  // namespace

std::vector<Clip> read_clips(const nlohmann::json& root, const ClipModelTarget& target, const KeyframeData& data, IssueSink& sink) {
  if (!root.is_object()) return {};
  return ClipReader(root, target, data, sink).read();
}

}  // namespace tsk
