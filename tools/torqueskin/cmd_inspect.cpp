// `torqueskin inspect FILE [--format text|json] [--mesh NAME]`: what the loader sees in an asset, so
// users can pick --mesh / --joint and see which quirks of their file were handled (<torqueskin/inspect.h>).
#include <torqueskin/inspect.h>
#include <torqueskin/types.h>

#include <cstdio>
#include <string>

#include "commands.h"
#include "exit_status.h"
#include "log.h"

namespace tsk::cli {

namespace {

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s.empty() ? "-" : s;
}

void print_text(const AssetInspection& a) {
  std::printf("%s\n", a.file.c_str());
  std::printf("  generator: %s\n", a.generator.empty() ? "-" : a.generator.c_str());
  std::printf("  extensions used: %s; required: %s\n", join(a.extensions_used).c_str(), join(a.extensions_required).c_str());
  std::printf("  nodes: %zu (%zu named, %zu with a matrix, %zu with TRS), skins: %zu, animations: %zu, sparse accessors: %zu\n", a.nodes,
              a.named_nodes, a.matrix_nodes, a.trs_nodes, a.skins, a.animations, a.sparse_accessors);
  for (const auto& m : a.meshes) {
    std::printf("  mesh node %s (node %d%s): mesh %d%s, skin %d\n", m.label.c_str(), m.node, m.root ? ", a root" : ", not a root", m.mesh,
                m.mesh_name.empty() ? "" : (" '" + m.mesh_name + "'").c_str(), m.skin);
    std::printf("    primitives: %zu (%zu Draco, %zu non-indexed); attributes: %s\n", m.primitives, m.draco_primitives,
                m.non_indexed_primitives, join(m.attributes).c_str());
    if (!m.quantized_attributes.empty()) std::printf("    quantized attributes: %s\n", join(m.quantized_attributes).c_str());
    if (m.morph_targets) {
      std::string w;
      for (double x : m.morph_weights) w += (w.empty() ? "" : ", ") + std::to_string(x);
      std::printf("    morph targets: %zu, default weights [%s] (applied before skinning)\n", m.morph_targets, w.c_str());
    }
    if (!m.error.empty()) {
      std::printf("    error: %s\n", m.error.c_str());
      continue;
    }
    std::printf("    vertices: %zu glTF, %zu after welding (tolerance %.3g); triangles: %zu, %zu welded, %zu collapsed\n", m.vertices,
                m.welded_vertices, m.weld_tolerance, m.triangles, m.welded_triangles, m.collapsed_triangles);
    if (m.rest_min.size() == 3 && m.rest_max.size() == 3)
      std::printf("    rest pose bounds (world): [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g]\n", m.rest_min[0], m.rest_min[1], m.rest_min[2],
                  m.rest_max[0], m.rest_max[1], m.rest_max[2]);
    if (m.skin < 0) continue;
    std::string hist;
    for (size_t k = 1; k < m.influence_histogram.size(); ++k)
      if (m.influence_histogram[k])
        hist += (hist.empty() ? "" : ", ") + std::to_string(k) + ": " + std::to_string(m.influence_histogram[k]);
    std::printf("    influences per vertex: max %zu, mean %.2f (%zu JOINTS_n sets) [%s]; renormalized: %zu vertices\n", m.max_influences,
                m.mean_influences, m.joint_sets, hist.c_str(), m.renormalized_vertices);
    std::printf("    joints (%zu): skin index, node, label, parent joint, welded vertices mainly on it\n", m.joints.size());
    for (size_t k = 0; k < m.joints.size(); ++k) {
      const auto& j = m.joints[k];
      std::printf("      %3zu  node %3d  %-24s parent %3d  %6zu\n", k, j.node, j.label.c_str(), j.parent_joint, j.dominant_vertices);
    }
  }
  if (a.warnings.empty()) std::printf("  warnings: none\n");
  for (const auto& w : a.warnings) std::printf("  warning: %s\n", w.c_str());
}

}  // namespace

int run_inspect(const GlobalArgs& global, const InspectArgs& args) {
  (void)global;
  try {
    const AssetInspection a = inspect_asset(args.file, args.mesh);
    if (args.format == "json")
      std::printf("%s\n", inspection_to_json(a).c_str());
    else
      print_text(a);
    for (const auto& m : a.meshes)
      if (!m.error.empty()) return finish_stdout(1);
    return finish_stdout(0);
  } catch (const Error& e) {
    return report_failure(e);
  }
}

}  // namespace tsk::cli
