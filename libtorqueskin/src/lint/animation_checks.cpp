#include "lint/animation_checks.h"

#include "animation/clip_reader.h"

namespace tsk::lint {

namespace {

// Lint's accessors as the clip reader's KeyframeData: what GltfData could not read it has reported.
class LintKeyframes : public KeyframeData {
 public:
  explicit LintKeyframes(const GltfData& data) : data_(data) {}
  bool describe(int64_t index, KeyframeAccessor& out) const override {
    const AccessorDesc* a = data_.accessor(index);
    if (!a) return false;
    out.component_type = a->component_type;
    out.components = a->components;
    out.normalized = a->normalized;
    out.count = a->count;
    out.has_view = a->has_view;
    out.sparse_count = a->sparse ? a->sparse_count : 0;
    return true;
  }
  bool read(int64_t index, const std::string& /*where*/, std::vector<double>& out) const override { return data_.read_doubles(index, out); }

 private:
  const GltfData& data_;
};

// Once per finding whose torque range could be read (the reader has said what is wrong otherwise).
class OncePerIssue : public IssueSink {
 public:
  explicit OncePerIssue(IssueSink& out) : out_(out) {}
  void add(const std::string& code, const std::string& pointer, const std::string& message) override {
    for (const auto& [c, p] : seen_)
      if (c == code && p == pointer) return;
    seen_.emplace_back(code, pointer);
    out_.add(code, pointer, message);
  }

 private:
  IssueSink& out_;
  std::vector<std::pair<std::string, std::string>> seen_;
};

}  // namespace

void check_animations(const json& doc, const GltfData& data, const std::vector<ExtensionFinding>& findings, Collector& report) {
  if (!doc.is_object() || !doc.contains("animations")) return;
  const LintKeyframes keys(data);
  // Several models: each checks the clips against itself; a problem of the clip itself is said once.
  OncePerIssue sink(report);
  for (const ExtensionFinding& f : findings) {
    if (!f.header_ok) continue;
    ClipModelTarget target;
    target.node = static_cast<int>(f.node);
    const json& node = doc["nodes"][static_cast<size_t>(f.node)];
    if (node.contains("mesh") && node["mesh"].is_number_integer()) target.mesh = node["mesh"].get<int64_t>();
    target.several_channels = f.model.several_channels();
    if (target.several_channels)
      for (const TorqueChannel& c : f.model.channels) target.ranges.emplace_back(c.min, c.max);
    else
      target.ranges.emplace_back(f.model.torque_min, f.model.torque_max);
    read_clips(doc, target, keys, sink);
  }
}

}  // namespace tsk::lint
