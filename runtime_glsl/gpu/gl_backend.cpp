// OpenGL 4.5 core plumbing for GpuEvaluator, headless: an EGL display on the surfaceless platform
// (Mesa), else the device platform, a context with no surface, GL 4.3-style buffers, and the
// dispatches of tsk_gl.h. GL entry points come from GLVND's libOpenGL.
#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "backend.h"
#include "tsk_embedded_shaders.h"
#include "tsk_gl.h"

namespace tsk {

namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class GlBackend final : public GpuEvaluator::Backend {
 public:
  GlBackend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
    try {
      init(blob, output_bytes, narrow_level);
    } catch (...) {
      cleanup();
      throw;
    }
  }
  ~GlBackend() override { cleanup(); }

  void run(const float* frame, size_t frame_bytes, float* output, size_t output_bytes) override {
    make_current();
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

  void make_current() {
    if (eglGetCurrentContext() != context_ && !eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw Error("EGL: eglMakeCurrent failed (error 0x" + hex(eglGetError()) + ")");
  }

  EGLDisplay open_display() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (get_platform_display && has_extension(client, "EGL_MESA_platform_surfaceless")) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
    }
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (get_platform_display && query_devices && has_extension(client, "EGL_EXT_platform_device")) {
      EGLDeviceEXT devices[16];
      EGLint n = 0;
      if (query_devices(16, devices, &n))
        for (EGLint i = 0; i < n; ++i) {
          EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
        }
    }
    throw Error("EGL: no headless display (neither the surfaceless nor the device platform initialised); install libegl-mesa0");
  }

  void init(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
    display_ = open_display();
    if (!eglBindAPI(EGL_OPENGL_API)) throw Error("EGL: eglBindAPI(EGL_OPENGL_API) failed");
    EGLConfig config = nullptr;
    if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint n = 0;
      if (!eglChooseConfig(display_, attribs, &config, 1, &n) || n < 1) throw Error("EGL: no OpenGL config");
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx_attribs);
    if (context_ == EGL_NO_CONTEXT) throw Error("EGL: could not create an OpenGL 4.5 core context (error 0x" + hex(eglGetError()) + ")");
    make_current();
    name_ = std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + " " +
            reinterpret_cast<const char*>(glGetString(GL_RENDERER));

    const size_t sizes[4] = {blob.bytes(), blob.frame_bytes(), blob.work_bytes(), output_bytes};
    glGenBuffers(4, buffers_);
    for (int b = 0; b < 4; ++b) {
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[b]);
      glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(std::max<size_t>(16, sizes[b])), b == 0 ? blob.words.data() : nullptr,
                   b == 0 ? GL_STATIC_DRAW : b == 1 ? GL_DYNAMIC_DRAW : b == 3 ? GL_DYNAMIC_READ : GL_DYNAMIC_COPY);
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    using namespace gpu::embedded;
    const char* sources[gpu::kPassCount] = {glsl_features, glsl_skin, glsl_gradient, glsl_rhs, glsl_solve_forward, glsl_solve_backward, glsl_normals};
    gpu::gl::BufferRange ranges[4];
    for (int b = 0; b < 4; ++b) ranges[b] = {buffers_[b], 0, static_cast<GLsizeiptr>(std::max<size_t>(16, sizes[b]))};
    std::string log;
    if (!runtime_.create(sources, blob.words.data(), ranges[0], ranges[1], ranges[2], ranges[3], {}, &log, narrow_level))
      throw Error("OpenGL: a torqueskin shader did not compile: " + log);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw Error("OpenGL: error 0x" + hex(e) + " while setting up the torqueskin passes");
  }

  void cleanup() {
    if (context_ != EGL_NO_CONTEXT) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);  // no throw: runs in the destructor
      runtime_.destroy();
      if (buffers_[0]) glDeleteBuffers(4, buffers_);
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
    }
    // The display is shared per process by EGL: not terminated, so other contexts on it survive.
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  GLuint buffers_[4] = {};
  gpu::gl::Runtime runtime_;
  std::string name_;
};

}  // namespace

std::unique_ptr<GpuEvaluator::Backend> make_gl_backend(const GpuBlob& blob, size_t output_bytes, uint32_t narrow_level) {
  return std::make_unique<GlBackend>(blob, output_bytes, narrow_level);
}

}  // namespace tsk
