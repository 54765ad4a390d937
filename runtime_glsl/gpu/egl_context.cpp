#include "egl_context.h"

#include <EGL/eglext.h>
#include <torqueskin/types.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace tsk {

namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string hex(unsigned v) {
  char s[16];
  std::snprintf(s, sizeof s, "%x", v);
  return s;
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

}  // namespace

EglContext::EglContext() {
  display_ = open_display();
  if (!eglBindAPI(EGL_OPENGL_API)) throw Error("EGL: eglBindAPI(EGL_OPENGL_API) failed");
  EGLConfig config = nullptr;
  if (!has_extension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
    const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(display_, attribs, &config, 1, &n) || n < 1) throw Error("EGL: no OpenGL config");
  }
  const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx_attribs);
  if (context_ == EGL_NO_CONTEXT) throw Error("EGL: could not create an OpenGL 4.5 core context (error 0x" + hex(eglGetError()) + ")");
  make_current();
}

EglContext::~EglContext() {
  if (context_ == EGL_NO_CONTEXT) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // The display is shared per process by EGL: not terminated, so other contexts on it survive.
}

void EglContext::make_current() {
  if (!try_make_current()) throw Error("EGL: eglMakeCurrent failed (error 0x" + hex(eglGetError()) + ")");
}

bool EglContext::try_make_current() noexcept {
  return eglGetCurrentContext() == context_ || eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
}

}  // namespace tsk
