// Shaded renders of a triangle mesh by ray casting with Embree: orthographic camera, two-sided
// Lambert shading with a head light, per-vertex colours interpolated across each triangle, 2×2
// samples per pixel. Deterministic for a given Embree build (one ray per sample, fixed order).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "render/image.h"

namespace tsk::render {

struct RenderMesh {
  std::vector<float> positions;     // 3 per vertex
  std::vector<uint32_t> triangles;  // 3 per triangle
  std::vector<float> colors;        // 3 per vertex; empty = light grey
};

// An orthographic view: the image plane spans `half_height` above and below `center`, looking
// along `forward`, with `up` pointing up in the image.
struct Camera {
  std::array<double, 3> center{}, forward{0, 0, -1}, up{0, 1, 0};
  double half_height = 1.0;
};

// A camera that frames every mesh (same view for all, so panels compare): it looks along the
// direction in which the points spread least (the normal of a bent limb's plane) with the longest
// spread horizontal in the image, for panels of the given aspect (width / height).
Camera frame_meshes(const std::vector<const RenderMesh*>& meshes, double aspect, double margin = 1.08);

// A camera that frames every mesh seen along `forward` with `up` (made perpendicular to it) up in
// the image: a fixed view, such as a standing body's front (glTF: +Y up, the front faces +Z).
Camera frame_meshes_facing(const std::vector<const RenderMesh*>& meshes, double aspect, const std::array<double, 3>& forward,
                           const std::array<double, 3>& up, double margin = 1.08);

// Renders into the w×h rectangle of `img` at (x0, y0); background pixels are left as they are.
void render_mesh(const RenderMesh& mesh, const Camera& camera, Image& img, int x0, int y0, int w, int h);

}  // namespace tsk::render
