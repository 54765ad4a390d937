// tsk_gl.h — header-only OpenGL 4.3+ host helper for the torqueskin GLSL runtime.
//
// Include your GL 4.3 function declarations first (glad, GLEW, or <GL/glcorearb.h> with
// GL_GLEXT_PROTOTYPES). Takes engine-owned buffer objects (blob, frame, work, output) and the GLSL
// source of the 7 passes, compiled here without VULKAN defined: the self-contained texts with the
// prelude spliced in (installed as share/torqueskin/shaders/<pass>.comp; in a build tree
// runtime_glsl/glsl/<pass>.comp), not runtime_glsl/shaders/*.comp, whose #include GL does not resolve.
// create() compiles the programs and writes every dispatch's parameters into one small uniform buffer
// (the only GL object the helper owns); dispatch() then issues the frame's dispatches with
// glMemoryBarrier between them. Nothing is allocated after create(). Per frame the engine updates
// the frame buffer (glBufferSubData or a persistent mapping) before dispatch().
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "tsk_layout.h"

namespace tsk::gpu::gl {

struct BufferRange {
  GLuint buffer = 0;
  GLintptr offset = 0;
  GLsizeiptr size = 0;
};

class Runtime {
 public:
  // sources: GLSL text per pass (indexed by tsk::gpu::Pass), each starting with its #version line.
  // blob_words: a host copy of the blob. On failure returns false and puts the compiler log in *log.
  bool create(const char* const sources[kPassCount], const uint32_t* blob_words, BufferRange blob, BufferRange frame, BufferRange work,
              BufferRange output, const OutputLayout& layout = {}, std::string* log = nullptr, uint32_t narrow_level = kNarrowLevel) {
    ranges_[0] = blob;
    ranges_[1] = frame;
    ranges_[2] = work;
    ranges_[3] = output;
    for (uint32_t p = 0; p < kPassCount; ++p) {
      programs_[p] = compile(sources[p], log);
      if (!programs_[p]) return false;
    }
    GLint align = 256;
    glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &align);
    stride_ = (static_cast<GLsizeiptr>(sizeof(PassParams)) + align - 1) / align * align;
    std::vector<DispatchDesc> list;
    frame_dispatches(blob_words, layout, list, narrow_level);
    std::vector<unsigned char> params(list.size() * static_cast<size_t>(stride_), 0);
    dispatches_.clear();
    for (size_t i = 0; i < list.size(); ++i) {
      const GLintptr offset = static_cast<GLintptr>(i) * stride_;
      std::copy(reinterpret_cast<const unsigned char*>(&list[i].params),
                reinterpret_cast<const unsigned char*>(&list[i].params) + sizeof(PassParams), params.begin() + offset);
      dispatches_.push_back({list[i].pass, list[i].groups, offset});
    }
    glGenBuffers(1, &params_buffer_);
    glBindBuffer(GL_UNIFORM_BUFFER, params_buffer_);
    glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(params.size()), params.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
    return true;
  }

  // Issues the frame. `final_barrier`: what reads the output next (vertex pulling by default;
  // add GL_BUFFER_UPDATE_BARRIER_BIT to read it back with glGetBufferSubData).
  void dispatch(GLbitfield final_barrier = GL_VERTEX_ATTRIB_ARRAY_BARRIER_BIT) const {
    for (GLuint b = 0; b < 4; ++b)
      if (ranges_[b].buffer) glBindBufferRange(GL_SHADER_STORAGE_BUFFER, b, ranges_[b].buffer, ranges_[b].offset, ranges_[b].size);
    uint32_t bound = kPassCount;
    for (size_t i = 0; i < dispatches_.size(); ++i) {
      const Dispatch& d = dispatches_[i];
      if (d.pass != bound) glUseProgram(programs_[bound = d.pass]);
      glBindBufferRange(GL_UNIFORM_BUFFER, 0, params_buffer_, d.params, static_cast<GLsizeiptr>(sizeof(PassParams)));
      glDispatchCompute(d.groups, 1, 1);
      if (d.pass == kPassFeatures) continue;  // skinning does not read it
      glMemoryBarrier(i + 1 == dispatches_.size() ? final_barrier : GL_SHADER_STORAGE_BARRIER_BIT);
    }
    glUseProgram(0);
  }

  size_t dispatch_count() const { return dispatches_.size(); }

  void destroy() {
    for (GLuint& p : programs_) {
      if (p) glDeleteProgram(p);
      p = 0;
    }
    if (params_buffer_) glDeleteBuffers(1, &params_buffer_);
    params_buffer_ = 0;
  }

  // Compiles one pass: the source's #version line, then the GL flavour (no VULKAN macro).
  static GLuint compile(const char* source, std::string* log) {
    const std::string text(source);
    const size_t eol = text.find('\n');
    const std::string version = text.substr(0, eol + 1), body = "#line 2\n" + text.substr(eol + 1);
    const char* parts[2] = {version.c_str(), body.c_str()};
    const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
    glShaderSource(shader, 2, parts, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      if (log) *log = info_log(shader, false);
      glDeleteShader(shader);
      return 0;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, shader);
    glLinkProgram(program);
    glDeleteShader(shader);
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      if (log) *log = info_log(program, true);
      glDeleteProgram(program);
      return 0;
    }
    return program;
  }

 private:
  static std::string info_log(GLuint object, bool program) {
    GLint length = 0;
    if (program)
      glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else
      glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string s(static_cast<size_t>(length > 0 ? length : 1), '\0');
    if (program)
      glGetProgramInfoLog(object, length, nullptr, &s[0]);
    else
      glGetShaderInfoLog(object, length, nullptr, &s[0]);
    return s;
  }
  struct Dispatch {
    uint32_t pass, groups;
    GLintptr params;  // offset of its PassParams in params_buffer_
  };
  BufferRange ranges_[4];
  GLuint programs_[kPassCount] = {};
  GLuint params_buffer_ = 0;
  GLsizeiptr stride_ = 256;
  std::vector<Dispatch> dispatches_;
};

}  // namespace tsk::gpu::gl
