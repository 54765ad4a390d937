#include "render/raycast.h"

#include <torqueskin/types.h>

#include <embree3/rtcore.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>

namespace tsk::render {

namespace {

using V3 = Eigen::Vector3d;
V3 v3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// Smooth normals accumulated over vertices that share a position (glTF splits vertices at UV
// seams; without this the seam would show as a crease).
std::vector<V3> smooth_normals(const RenderMesh& m) {
  const size_t nv = m.positions.size() / 3;
  std::map<std::array<float, 3>, uint32_t> same;
  std::vector<uint32_t> key(nv);
  for (size_t v = 0; v < nv; ++v)
    key[v] =
        same.emplace(std::array<float, 3>{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]}, static_cast<uint32_t>(v))
            .first->second;
  std::vector<V3> n(nv, V3::Zero());
  auto p = [&](uint32_t v) { return V3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]); };
  for (size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    const uint32_t a = m.triangles[t], b = m.triangles[t + 1], c = m.triangles[t + 2];
    const V3 fn = (p(b) - p(a)).cross(p(c) - p(a));
    n[key[a]] += fn;
    n[key[b]] += fn;
    n[key[c]] += fn;
  }
  for (size_t v = 0; v < nv; ++v) n[v] = n[key[v]].normalized();
  return n;
}

}  // namespace

namespace {

// The mean of every mesh's vertices; false when there are none.
bool mean_of(const std::vector<const RenderMesh*>& meshes, V3& mean) {
  mean = V3::Zero();
  size_t count = 0;
  for (const RenderMesh* m : meshes)
    for (size_t v = 0; v + 2 < m->positions.size(); v += 3, ++count) mean += V3(m->positions[v], m->positions[v + 1], m->positions[v + 2]);
  if (!count) return false;
  mean /= static_cast<double>(count);
  return true;
}

// The camera looking along `forward` with `up` up (orthonormal), centred on the meshes' extent in
// the image plane and sized to hold it in a panel of the given aspect.
Camera frame_along(const std::vector<const RenderMesh*>& meshes, const V3& mean, const V3& forward, const V3& up, const V3& right,
                   double aspect, double margin) {
  Camera cam;
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const RenderMesh* m : meshes)
    for (size_t v = 0; v + 2 < m->positions.size(); v += 3) {
      const V3 d = V3(m->positions[v], m->positions[v + 1], m->positions[v + 2]) - mean;
      lo_x = std::min(lo_x, d.dot(right)), hi_x = std::max(hi_x, d.dot(right));
      lo_y = std::min(lo_y, d.dot(up)), hi_y = std::max(hi_y, d.dot(up));
    }
  const V3 c = mean + right * 0.5 * (lo_x + hi_x) + up * 0.5 * (lo_y + hi_y);
  cam.center = {c.x(), c.y(), c.z()};
  cam.forward = {forward.x(), forward.y(), forward.z()};
  cam.up = {up.x(), up.y(), up.z()};
  cam.half_height = margin * 0.5 * std::max(hi_y - lo_y, (hi_x - lo_x) / aspect);
  if (!(cam.half_height > 0)) cam.half_height = 1.0;
  return cam;
}

}  // namespace

Camera frame_meshes(const std::vector<const RenderMesh*>& meshes, double aspect, double margin) {
  V3 mean;
  if (!mean_of(meshes, mean)) return Camera{};
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const RenderMesh* m : meshes)
    for (size_t v = 0; v + 2 < m->positions.size(); v += 3) {
      const V3 d = V3(m->positions[v], m->positions[v + 1], m->positions[v + 2]) - mean;
      cov += d * d.transpose();
    }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  V3 forward = eig.eigenvectors().col(0), right = eig.eigenvectors().col(2);
  // Fixed signs, so the view does not flip with the eigen solver's choice.
  if (forward.z() > 0 || (forward.z() == 0 && forward.y() > 0)) forward = -forward;
  if (right.x() < 0) right = -right;
  const V3 up = right.cross(forward).normalized();
  right = forward.cross(up);
  return frame_along(meshes, mean, forward, up, right, aspect, margin);
}

Camera frame_meshes_facing(const std::vector<const RenderMesh*>& meshes, double aspect, const std::array<double, 3>& forward,
                           const std::array<double, 3>& up, double margin) {
  V3 mean;
  if (!mean_of(meshes, mean)) return Camera{};
  const V3 f = v3(forward).normalized();
  const V3 u = (v3(up) - v3(up).dot(f) * f).normalized();  // made perpendicular to the view direction
  return frame_along(meshes, mean, f, u, f.cross(u), aspect, margin);
}

void render_mesh(const RenderMesh& mesh, const Camera& cam, Image& img, int x0, int y0, int w, int h) {
  const size_t nv = mesh.positions.size() / 3, nt = mesh.triangles.size() / 3;
  if (!nv || !nt || w <= 0 || h <= 0) return;
  RTCDevice device = rtcNewDevice("threads=1");  // one thread: reproducible and cheap for small meshes
  if (!device) throw Error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  std::copy(mesh.positions.begin(), mesh.positions.end(), vb);
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  std::copy(mesh.triangles.begin(), mesh.triangles.end(), ib);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);

  const std::vector<V3> normals = smooth_normals(mesh);
  const V3 f = v3(cam.forward).normalized(), up = v3(cam.up).normalized(), right = f.cross(up), c = v3(cam.center);
  const double scale = cam.half_height / (0.5 * h);
  double radius = 0.0;
  for (size_t v = 0; v < nv; ++v)
    radius = std::max(radius, (V3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]) - c).norm());
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      double acc[3] = {0, 0, 0};
      int hits = 0;
      for (int s = 0; s < 4; ++s) {
        const double sx = (px + 0.25 + 0.5 * (s % 2) - 0.5 * w) * scale, sy = (0.5 * h - (py + 0.25 + 0.5 * (s >= 2 ? 1.0 : 0.0))) * scale;
        const V3 o = c + right * sx + up * sy - f * (2.0 * radius + 1.0);
        RTCRayHit rh{};
        rh.ray.org_x = static_cast<float>(o.x()), rh.ray.org_y = static_cast<float>(o.y()), rh.ray.org_z = static_cast<float>(o.z());
        rh.ray.dir_x = static_cast<float>(f.x()), rh.ray.dir_y = static_cast<float>(f.y()), rh.ray.dir_z = static_cast<float>(f.z());
        rh.ray.tnear = 0.f;
        rh.ray.tfar = 1e30f;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        ++hits;
        const uint32_t* t = &mesh.triangles[3 * rh.hit.primID];
        const double u = rh.hit.u, v = rh.hit.v, w0 = 1.0 - u - v;
        const V3 n = (w0 * normals[t[0]] + u * normals[t[1]] + v * normals[t[2]]).normalized();
        const double light = 0.22 + 0.78 * std::abs(n.dot(f));
        for (int k = 0; k < 3; ++k) {
          double col = 0.8;
          if (!mesh.colors.empty()) col = w0 * mesh.colors[3 * t[0] + k] + u * mesh.colors[3 * t[1] + k] + v * mesh.colors[3 * t[2] + k];
          acc[k] += col * light;
        }
      }
      if (!hits) continue;
      // Partly covered pixels blend with the background (anti-aliased silhouettes).
      const Rgb col{static_cast<float>(acc[0] / hits), static_cast<float>(acc[1] / hits), static_cast<float>(acc[2] / hits)};
      img.blend(x0 + px, y0 + py, col, hits / 4.f);
    }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
}

}  // namespace tsk::render
