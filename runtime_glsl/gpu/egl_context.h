// A headless OpenGL 4.5 core context through EGL: a display on Mesa's surfaceless platform, else on
// the device platform, and a context with no surface (buffers and FBOs only). Used by the GL backend
// and by the render test, which draws the runtime's output buffer itself.
#pragma once
#include <EGL/egl.h>

namespace tsk {

class EglContext {
 public:
  // Creates the context and makes it current; throws tsk::Error saying why there is none.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on this thread if it is not; throws tsk::Error when EGL refuses.
  void make_current();
  // The same without throwing (for destructors); false when EGL refuses.
  bool try_make_current() noexcept;

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace tsk
