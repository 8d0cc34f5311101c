#pragma once
// The OpenGL and OSMesa entry points the renderer calls, loaded from libOSMesa at the first
// render, not linked. Linking libOSMesa loads LLVM into every process, about 50 ms of start-up
// (relocations and page faults, measured with `perf stat` on a program that only links it),
// which every `cmasim run` without pictures, every sweep and every `validate` paid for nothing.
// Renderer code calls gl_api().glClear(...) where it would call glClear(...); the types come
// from the GL headers' own declarations (decltype), so a signature cannot be mistyped here.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES  // declares the GL 3.3 functions, for decltype only
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

namespace cmasim::render {

#define CMASIM_GL_FUNCTIONS(X)  \
  X(OSMesaCreateContextAttribs) \
  X(OSMesaDestroyContext)       \
  X(OSMesaGetCurrentContext)    \
  X(OSMesaMakeCurrent)          \
  X(OSMesaPixelStore)           \
  X(glAttachShader)             \
  X(glBindBuffer)               \
  X(glBindVertexArray)          \
  X(glBufferData)               \
  X(glBufferSubData)            \
  X(glClear)                    \
  X(glClearColor)               \
  X(glClearDepth)               \
  X(glCompileShader)            \
  X(glCreateProgram)            \
  X(glCreateShader)             \
  X(glCullFace)                 \
  X(glDeleteProgram)            \
  X(glDeleteShader)             \
  X(glDepthFunc)                \
  X(glDisable)                  \
  X(glDrawArrays)               \
  X(glDrawElementsInstanced)    \
  X(glEnable)                   \
  X(glEnableVertexAttribArray)  \
  X(glFinish)                   \
  X(glFrontFace)                \
  X(glGenBuffers)               \
  X(glGenVertexArrays)          \
  X(glGetError)                 \
  X(glGetProgramInfoLog)        \
  X(glGetProgramiv)             \
  X(glGetShaderInfoLog)         \
  X(glGetShaderiv)              \
  X(glGetString)                \
  X(glGetUniformLocation)       \
  X(glLinkProgram)              \
  X(glPixelStorei)              \
  X(glReadPixels)               \
  X(glShaderSource)             \
  X(glUniform3fv)               \
  X(glUniformMatrix4fv)         \
  X(glUseProgram)               \
  X(glVertexAttribDivisor)      \
  X(glVertexAttribPointer)      \
  X(glViewport)

struct GlApi {
#define CMASIM_GL_POINTER(name) decltype(&::name) name = nullptr;
  CMASIM_GL_FUNCTIONS(CMASIM_GL_POINTER)
#undef CMASIM_GL_POINTER
};

// The entry points, loaded once (thread-safe) on the first call. Throws RenderError, naming
// the library and the missing function, when libOSMesa cannot be loaded.
const GlApi& gl_api();

}  // namespace cmasim::render
