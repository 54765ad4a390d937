// Headless render of the GLSL runtime's output: the fitted arm at one held-out pose and three torques
// (trained min, mid, max), drawn by OpenGL 4.5 (llvmpipe through surfaceless EGL) into an FBO. The
// GPU image takes its vertices straight from the runtime's output buffer (bound as the vertex buffer,
// no read-back); the reference image draws the CPU evaluator's result, uploaded into a buffer of the
// same layout, with the same program and camera. The two must agree pixel for pixel (up to
// rasterisation of fp32 differences at silhouettes), and the three torques must differ from each
// other, so a renderer that ignored the torque (or the runtime's buffer) fails. PNGs go to the scratch dir.
#include <gtest/gtest.h>
#include <torqueskin/evaluate.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <torqueskin/fitted_asset.h>
#include <torqueskin/pose.h>

#ifdef TSK_HAVE_GPU
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <torqueskin/gpu_blob.h>
#include "egl_context.h"  // the GL backend's headless context
#include "tsk_gl.h"

// The PNG writer, compiled here with internal linkage (the library exports nothing of stb).
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace tsk {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 256;  // image width = height, pixels
// GPU vs CPU image, per 8-bit channel: the positions agree to ~1e-6 × diagonal, far below a pixel
// (~4e-3 × diagonal here), so only shading rounding (±1) and the odd silhouette pixel that the fp32
// difference flips may differ; those flips are bounded by count, not value. Measured on llvmpipe:
// mean 2e-5, max 1, no pixel off by more than 8.
constexpr double kMaxMeanDifference = 0.01;   // mean |Δ| over all channels of all pixels
constexpr double kMaxDifferingPixels = 2e-4;  // fraction of pixels with a channel off by > 8 (13 of 65536)
// Torque against torque (GPU images): the muscle's bulge must show. Measured: mean 0.03–0.08 and
// 0.14–0.45% of the pixels off by > 8 (mid vs max is the closest pair).
constexpr double kMinTorqueMeanDifference = 0.01;
constexpr double kMinTorqueDifferingPixels = 5e-4;

// ---- GL plumbing ---------------------------------------------------------------------------------

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

GLuint compile_stage(GLenum stage, const char* source) {
  const GLuint s = glCreateShader(stage);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    ADD_FAILURE() << "shader did not compile: " << log;
  }
  return s;
}

// Lambert shading of world-space positions and normals under a fixed orthographic camera.
constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 view_projection;
out vec3 world_normal;
void main() {
  world_normal = normal;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";
constexpr const char* kFragmentShader = R"(#version 450 core
in vec3 world_normal;
uniform vec3 light_direction;  // towards the light, unit
out vec4 color;
void main() {
  vec3 n = normalize(world_normal);
  if (!gl_FrontFacing) n = -n;  // the arm is closed, but keep any inside view lit consistently
  float lambert = max(dot(n, light_direction), 0.0);
  color = vec4(vec3(0.85, 0.62, 0.50) * (0.15 + 0.85 * lambert), 1.0);
}
)";

// One vertex buffer layout for both images: 3N position floats, then 3N normal floats (the runtime's
// default OutputLayout).
struct Renderer {
  GLuint program = 0, fbo = 0, color = 0, depth = 0, vao = 0, indices = 0;
  GLsizei index_count = 0;
  size_t vertices = 0;

  void create(const std::vector<Triangle>& triangles, size_t vertex_count) {
    vertices = vertex_count;
    program = glCreateProgram();
    const GLuint vert = compile_stage(GL_VERTEX_SHADER, kVertexShader), frag = compile_stage(GL_FRAGMENT_SHADER, kFragmentShader);
    glAttachShader(program, vert);
    glAttachShader(program, frag);
    glLinkProgram(program);
    glDeleteShader(vert);
    glDeleteShader(frag);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    EXPECT_TRUE(ok) << "render program did not link";

    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, kSize, kSize);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, kSize, kSize);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));

    std::vector<uint32_t> flat;
    for (const Triangle& t : triangles) flat.insert(flat.end(), t.begin(), t.end());
    index_count = static_cast<GLsizei>(flat.size());
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &indices);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices);  // recorded in the VAO
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(4 * flat.size()), flat.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glBindVertexArray(0);
  }

  // Draws `buffer` (positions then normals) and returns the image, top row first, RGBA8.
  std::vector<unsigned char> draw(GLuint buffer, const std::array<float, 16>& view_projection, const std::array<float, 3>& light) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, kSize, kSize);
    glEnable(GL_DEPTH_TEST);
    glClearColor(0.1f, 0.12f, 0.16f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "view_projection"), 1, GL_FALSE, view_projection.data());
    glUniform3fv(glGetUniformLocation(program, "light_direction"), 1, light.data());
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 12, reinterpret_cast<const void*>(12 * vertices));
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glUseProgram(0);
    std::vector<unsigned char> bottom_up(4ull * kSize * kSize), image(bottom_up.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, kSize, kSize, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    for (int y = 0; y < kSize; ++y)
      std::copy_n(bottom_up.begin() + 4ll * kSize * (kSize - 1 - y), 4 * kSize, image.begin() + 4ll * kSize * y);
    return image;
  }

  void destroy() {
    glDeleteProgram(program);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &color);
    glDeleteRenderbuffers(1, &depth);
    glDeleteVertexArrays(1, &vao);
    glDeleteBuffers(1, &indices);
  }
};

// Orthographic camera looking at the box's centre from a fixed oblique direction, the box's projected
// extent filling 90% of the image (column-major, as GL wants it).
std::array<float, 16> framing(const Vec3& lo, const Vec3& hi) {
  const Vec3 centre = 0.5 * (lo + hi);
  const Vec3 back = Vec3(0.45, 0.35, 1.0).normalized();  // camera → scene is −back
  const Vec3 right = Vec3::UnitY().cross(back).normalized(), up = back.cross(right);
  double half = 0.0, depth = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 p = Vec3(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z()) - centre;
    half = std::max({half, std::abs(p.dot(right)), std::abs(p.dot(up))});
    depth = std::max(depth, std::abs(p.dot(back)));
  }
  half /= 0.9;
  depth *= 1.1;
  Mat4 view = Mat4::Identity();
  view.block<1, 3>(0, 0) = right.transpose() / half;
  view.block<1, 3>(1, 0) = up.transpose() / half;
  view.block<1, 3>(2, 0) = -back.transpose() / depth;  // GL clip z: nearer = smaller
  view(0, 3) = -right.dot(centre) / half;
  view(1, 3) = -up.dot(centre) / half;
  view(2, 3) = back.dot(centre) / depth;
  std::array<float, 16> m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[4 * c + r] = static_cast<float>(view(r, c));
  return m;
}

struct ImageDifference {
  double mean = 0.0;       // mean |Δ| per channel (0..255)
  int max = 0;             // largest |Δ| of any channel
  double differing = 0.0;  // fraction of pixels with a channel off by more than 8
};

ImageDifference difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  ImageDifference d;
  size_t off = 0;
  for (size_t p = 0; p < a.size() / 4; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int delta = std::abs(int(a[4 * p + c]) - int(b[4 * p + c]));
      d.mean += delta;
      worst = std::max(worst, delta);
    }
    d.max = std::max(d.max, worst);
    off += worst > 8;
  }
  d.mean /= 3.0 * (a.size() / 4);
  d.differing = double(off) / (a.size() / 4);
  return d;
}

// The arm sample, fitted by the CLI into the scratch dir (once per CLI build).
fs::path fitted_arm(const fs::path& scratch, const fs::path& manifest) {
  const fs::path fitted = scratch / "arm_fitted.glb";
  if (!fs::exists(fitted) || fs::last_write_time(fitted) < fs::last_write_time(fs::path(TSK_CLI))) {
    const fs::path tmp = scratch / ("arm_" + std::to_string(::getpid()) + ".glb");
    EXPECT_EQ(std::system((std::string(TSK_CLI) + " --quiet fit " + manifest.string() + " -o " + tmp.string()).c_str()), 0);
    fs::rename(tmp, fitted);
  }
  return fitted;
}

TEST(GpuRender, RuntimeOutputBufferRendersLikeCpuReferenceAtThreeTorques) {
  std::unique_ptr<EglContext> gl;
  try {
    gl = std::make_unique<EglContext>();
  } catch (const Error& e) {
    GTEST_SKIP() << "no EGL display / GL 4.5 context: " << e.what();
  }
  std::printf("[ render   ] OpenGL %s, %s\n", reinterpret_cast<const char*>(glGetString(GL_VERSION)),
              reinterpret_cast<const char*>(glGetString(GL_RENDERER)));

  const fs::path scratch = fs::path(TSK_SCRATCH_DIR), arm = fs::path(TSK_SOURCE_DIR) / "samples" / "arm";
  fs::create_directories(scratch);
  const FittedAsset a = load_fitted_asset(fitted_arm(scratch, arm / "manifest.json").string());
  // A held-out pose: one the fit did not see (samples/arm/heldout.json lists these files).
  std::vector<std::string> warnings;
  const std::vector<Mat4> local = load_pose((arm / "heldout" / "000.glb").string(), a.skeleton, &warnings);
  ASSERT_EQ(local.size(), a.skeleton.rest_local.size());
  const TorqueModel& m = a.model;
  const size_t n = a.geometry.vertex_count();
  const double torques[3] = {m.torque_min, 0.5 * (m.torque_min + m.torque_max), m.torque_max};
  const char* labels[3] = {"min", "mid", "max"};

  // CPU reference at the three torques; the camera frames all three.
  Evaluator cpu(m, a.geometry, a.skeleton);
  std::vector<std::vector<float>> reference(3, std::vector<float>(6 * n));
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (int t = 0; t < 3; ++t) {
    cpu.evaluate(local.data(), torques[t], reference[t].data(), reference[t].data() + 3 * n);
    for (size_t v = 0; v < n; ++v) {
      const Vec3 p(reference[t][3 * v], reference[t][3 * v + 1], reference[t][3 * v + 2]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const std::array<float, 16> camera = framing(lo, hi);
  const Vec3 l = Vec3(0.3, 0.8, 0.6).normalized();
  const std::array<float, 3> light = {float(l.x()), float(l.y()), float(l.z())};

  // The runtime, engine-style: our buffers, tsk_gl.h, the shipped GLSL sources (the self-contained
  // texts the install ships, prelude spliced in: GL does not resolve the repository sources' #include).
  const GpuBlob blob = pack_gpu_blob(m, a.geometry, a.skeleton);
  const size_t out_bytes = 4 * 6 * n;
  GLuint buf[5];  // blob, frame, work, output (= the GPU image's vertex buffer), CPU vertex buffer
  glGenBuffers(5, buf);
  const size_t sizes[5] = {blob.bytes(), blob.frame_bytes(), blob.work_bytes(), out_bytes, out_bytes};
  for (int b = 0; b < 5; ++b) {
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buf[b]);
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(std::max<size_t>(16, sizes[b])), b == 0 ? blob.words.data() : nullptr,
                 GL_DYNAMIC_DRAW);
  }
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  std::vector<std::string> texts;
  const char* sources[gpu::kPassCount];
  for (uint32_t p = 0; p < gpu::kPassCount; ++p)
    texts.push_back(read_text(fs::path(TSK_GLSL_SPLICED_DIR) / (std::string(gpu::kPassNames[p]) + ".comp")));
  for (uint32_t p = 0; p < gpu::kPassCount; ++p) sources[p] = texts[p].c_str();
  gpu::gl::Runtime runtime;
  std::string log;
  auto range = [&](int b) { return gpu::gl::BufferRange{buf[b], 0, GLsizeiptr(std::max<size_t>(16, sizes[b]))}; };
  ASSERT_TRUE(runtime.create(sources, blob.words.data(), range(0), range(1), range(2), range(3), {}, &log)) << log;

  Renderer renderer;
  renderer.create(a.geometry.triangles, n);
  GpuFrameScratch frame_scratch;
  std::vector<float> frame(blob.frame_bytes() / 4);
  std::vector<std::vector<unsigned char>> gpu_images;
  for (int t = 0; t < 3; ++t) {
    gpu_frame_input(blob, m, a.geometry, a.skeleton, local.data(), torques[t], frame_scratch, frame.data());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buf[1]);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(blob.frame_bytes()), frame.data());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    runtime.dispatch();  // ends with the vertex-attribute barrier: the draw reads buf[3] directly
    gpu_images.push_back(renderer.draw(buf[3], camera, light));

    glBindBuffer(GL_ARRAY_BUFFER, buf[4]);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(out_bytes), reference[t].data());
    std::vector<unsigned char> cpu_image = renderer.draw(buf[4], camera, light);
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

    for (const auto& [tag, image] : {std::pair{"gpu", &gpu_images.back()}, std::pair{"cpu", &cpu_image}}) {
      const fs::path png = scratch / ("arm_heldout0_tau_" + std::string(labels[t]) + "_" + tag + ".png");
      EXPECT_TRUE(stbi_write_png(png.c_str(), kSize, kSize, 4, image->data(), 4 * kSize)) << png;
      std::printf("[ render   ] wrote %s\n", png.c_str());
    }
    const ImageDifference d = difference(gpu_images.back(), cpu_image);
    std::printf("[ render   ] tau %s (%g %s): GPU vs CPU mean |diff| %.4g / 255, max %d, %.4g%% pixels off by > 8\n", labels[t], torques[t],
                m.torque_unit.c_str(), d.mean, d.max, 100.0 * d.differing);
    EXPECT_LT(d.mean, kMaxMeanDifference);
    EXPECT_LE(d.differing, kMaxDifferingPixels);
  }
  // Torque-blindness check: each pair of torques must give visibly different images.
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const ImageDifference d = difference(gpu_images[i], gpu_images[j]);
      std::printf("[ render   ] GPU tau %s vs %s: mean |diff| %.4g / 255, max %d, %.4g%% pixels off by > 8\n", labels[i], labels[j], d.mean,
                  d.max, 100.0 * d.differing);
      EXPECT_GT(d.mean, kMinTorqueMeanDifference) << "tau " << labels[i] << " and " << labels[j] << " render alike";
      EXPECT_GT(d.differing, kMinTorqueDifferingPixels) << "tau " << labels[i] << " and " << labels[j] << " render alike";
    }

  renderer.destroy();
  runtime.destroy();
  glDeleteBuffers(5, buf);
}

}  // namespace
}  // namespace tsk

#else
TEST(GpuRender, SkippedWithoutGlslRuntime) { GTEST_SKIP() << "built without the GLSL runtime (TSK_BUILD_GLSL=OFF)"; }
#endif
