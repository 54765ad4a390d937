// Anchor selection for the Poisson reconstruction (Wang, Pulli & Popović 2007 §5; docs/method.md §5 and
// §8 change 1): low-LBS-error vertices are fixed, and every connected component keeps some anchors
// so the reduced system stays SPD.
#include "fit/anchors.h"

#include <algorithm>
#include <numeric>
#include <string>

namespace tsk {

namespace {

void check_triangles(const char* function, size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& triangles) {
  for (size_t k = 0; k < triangles.size(); ++k) {
    for (const uint32_t v : triangles[k]) {
      if (v >= vertex_count) {
        throw Error(std::string(function) + ": triangle " + std::to_string(k) + " references vertex " + std::to_string(v) +
                    " but there are only " + std::to_string(vertex_count) +
                    " vertices; pass per-vertex data for the welded mesh the triangles index.");
      }
    }
  }
}

// Connected components over triangles (union-find). Returns, per vertex, the component's label (its
// smallest vertex index), or -1 for a vertex no triangle references.
std::vector<int64_t> component_labels(size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& triangles) {
  std::vector<uint32_t> parent(vertex_count);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&parent](uint32_t v) {
    while (parent[v] != v) {
      parent[v] = parent[parent[v]];
      v = parent[v];
    }
    return v;
  };
  std::vector<uint8_t> used(vertex_count, 0);
  for (const auto& tri : triangles) {
    for (int c = 0; c < 3; ++c) {
      used[tri[c]] = 1;
      const uint32_t a = find(tri[c]);
      const uint32_t b = find(tri[(c + 1) % 3]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root stays the smallest index
    }
  }
  std::vector<int64_t> label(vertex_count, -1);
  for (size_t v = 0; v < vertex_count; ++v) {
    if (used[v]) label[v] = find(static_cast<uint32_t>(v));
  }
  return label;
}

}  // namespace

std::vector<uint8_t> select_anchors(const std::vector<double>& lbs_error, const std::vector<std::array<uint32_t, 3>>& triangles,
                                    double threshold_relative, int min_anchors_per_component) {
  const size_t n = lbs_error.size();
  check_triangles("select_anchors", n, triangles);
  if (!(threshold_relative >= 0.0)) {
    throw Error("select_anchors: the relative threshold must be >= 0 (got " + std::to_string(threshold_relative) + "); about 0.01 works.");
  }
  if (min_anchors_per_component < 1) {
    throw Error(
        "select_anchors: each connected component needs at least 1 anchor for the Poisson system to be "
        "solvable (got min_anchors_per_component = " +
        std::to_string(min_anchors_per_component) + ").");
  }
  double largest = 0.0;
  for (size_t v = 0; v < n; ++v) {
    if (!(lbs_error[v] >= 0.0)) {
      throw Error("select_anchors: vertex " + std::to_string(v) + " has LBS error " + std::to_string(lbs_error[v]) +
                  "; errors must be >= 0 and not NaN.");
    }
    largest = std::max(largest, lbs_error[v]);
  }
  const double threshold = threshold_relative * largest;

  const std::vector<int64_t> label = component_labels(n, triangles);
  std::vector<uint8_t> anchor(n, 0);
  for (size_t v = 0; v < n; ++v) anchor[v] = (label[v] < 0 || lbs_error[v] <= threshold) ? 1 : 0;

  // Top up each component with its lowest-error free vertices (ties by index, so the result is
  // deterministic). Vertices are grouped by label through a sort rather than a hash map.
  std::vector<uint32_t> order;
  for (size_t v = 0; v < n; ++v) {
    if (label[v] >= 0) order.push_back(static_cast<uint32_t>(v));
  }
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    if (label[a] != label[b]) return label[a] < label[b];
    if (lbs_error[a] != lbs_error[b]) return lbs_error[a] < lbs_error[b];
    return a < b;
  });
  for (size_t begin = 0; begin < order.size();) {
    size_t end = begin;
    int count = 0;
    while (end < order.size() && label[order[end]] == label[order[begin]]) count += anchor[order[end++]];
    for (size_t i = begin; i < end && count < min_anchors_per_component; ++i) {
      if (!anchor[order[i]]) {
        anchor[order[i]] = 1;
        ++count;
      }
    }
    begin = end;
  }
  return anchor;
}

void dilate_free_region(std::vector<uint8_t>& anchor, const std::vector<std::array<uint32_t, 3>>& triangles, int rings) {
  const size_t n = anchor.size();
  check_triangles("dilate_free_region", n, triangles);
  if (rings < 0) {
    throw Error("dilate_free_region: the number of rings must be >= 0 (got " + std::to_string(rings) + ").");
  }
  const std::vector<int64_t> label = component_labels(n, triangles);
  std::vector<uint8_t> has_anchor(n, 0);  // indexed by component label
  for (int ring = 0; ring < rings; ++ring) {
    // A triangle touching a free vertex frees its other vertices; decided from the previous ring only.
    const std::vector<uint8_t> previous = anchor;
    for (const auto& tri : triangles) {
      if (!previous[tri[0]] || !previous[tri[1]] || !previous[tri[2]]) {
        for (const uint32_t v : tri) anchor[v] = 0;
      }
    }
    // A component left without anchors would make the reduced system singular: it keeps the
    // anchors it had before this ring (and so stops growing; later rings free nothing more there).
    std::fill(has_anchor.begin(), has_anchor.end(), 0);
    for (size_t v = 0; v < n; ++v) {
      if (label[v] >= 0 && anchor[v]) has_anchor[static_cast<size_t>(label[v])] = 1;
    }
    for (size_t v = 0; v < n; ++v) {
      if (label[v] >= 0 && !has_anchor[static_cast<size_t>(label[v])]) anchor[v] = previous[v];
    }
  }
}

}  // namespace tsk
