// OpenGL 4.5 core plumbing for GpuEvaluator, headless: a surfaceless EGL context (egl_context.h),
// GL 4.3-style buffers, and the dispatches of tsk_gl.h. GL entry points come from GLVND's libOpenGL.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <array>
#include <cstdio>
#include <memory>

#include "backend.h"
#include "egl_context.h"
#include "tsk_embedded_shaders.h"
#include "tsk_gl.h"

static_assert(std::size(tsk::gpu::embedded::spirv) == tsk::gpu::kPassCount && std::size(tsk::gpu::embedded::glsl) == tsk::gpu::kPassCount,
              "the embedded shaders are the passes, in Pass order");

namespace tsk {

namespace {

class GlBackend final : public GpuEvaluator::Backend {
 public:
  ~GlBackend() override { cleanup(); }

  void init(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
    egl_ = std::make_unique<EglContext>();
    name_ = std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + " " +
            reinterpret_cast<const char*>(glGetString(GL_RENDERER));

    const std::array<size_t, 4> sizes = buffer_bytes(blob, output_bytes);
    glGenBuffers(4, buffers_);
    gpu::gl::BufferRange ranges[4];
    for (int b = 0; b < 4; ++b) {
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[b]);
      glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(sizes[b]), b == 0 ? blob.words.data() : nullptr,
                   b == 0   ? GL_STATIC_DRAW
                   : b == 1 ? GL_DYNAMIC_DRAW
                   : b == 3 ? GL_DYNAMIC_READ
                            : GL_DYNAMIC_COPY);
      ranges[b] = {buffers_[b], 0, static_cast<GLsizeiptr>(sizes[b])};
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    std::string log;
    if (!runtime_.create(gpu::embedded::glsl, blob.words.data(), ranges[0], ranges[1], ranges[2], ranges[3], {}, &log, narrow_level))
      throw Error("OpenGL: a torqueskin shader did not compile: " + log);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
      throw Error("OpenGL: error 0x" + hex(e) + " while setting up the torqueskin passes");
  }

  void run(const float* frame, size_t frame_bytes, float* output, size_t output_bytes) override {
    egl_->make_current();
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[1]);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(frame_bytes), frame);
    runtime_.dispatch(GL_BUFFER_UPDATE_BARRIER_BIT);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[3]);
    glGetBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(output_bytes), output);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw Error("OpenGL: error 0x" + hex(e) + " while running the torqueskin passes");
  }

  std::string name() const override { return name_; }
  size_t dispatches() const override { return runtime_.dispatch_count(); }

 private:
  static std::string hex(unsigned v) {
    char s[16];
    std::snprintf(s, sizeof s, "%x", v);
    return s;
  }

  void cleanup() {
    if (!egl_) return;
    if (egl_->try_make_current()) {  // no throw: runs in the destructor
      runtime_.destroy();
      if (buffers_[0]) glDeleteBuffers(4, buffers_);
    }
    egl_.reset();
  }

  std::unique_ptr<EglContext> egl_;
  GLuint buffers_[4] = {};
  gpu::gl::Runtime runtime_;
  std::string name_;
};

}  // namespace

std::unique_ptr<GpuEvaluator::Backend> make_gl_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
  return make_backend<GlBackend>(blob, output_bytes, narrow_level);
}

}  // namespace tsk
