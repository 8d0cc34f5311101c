#include "gl_program.hpp"

#include <string>

#include "cmasim/render/render_error.hpp"

namespace cmasim::render {
namespace {

GLuint compile(GLenum type, const char* src) {
  const GLuint s = gl_api().glCreateShader(type);
  gl_api().glShaderSource(s, 1, &src, nullptr);
  gl_api().glCompileShader(s);
  GLint ok = 0;
  gl_api().glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl_api().glGetShaderInfoLog(s, sizeof log, nullptr, log);
    gl_api().glDeleteShader(s);
    throw RenderError(std::string("shader compile failed: ") + log);
  }
  return s;
}

}  // namespace

GLuint build_program(const char* vertex_src, const char* fragment_src) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_src);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_src);
  const GLuint p = gl_api().glCreateProgram();
  gl_api().glAttachShader(p, vs);
  gl_api().glAttachShader(p, fs);
  gl_api().glLinkProgram(p);
  gl_api().glDeleteShader(vs);
  gl_api().glDeleteShader(fs);
  GLint ok = 0;
  gl_api().glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl_api().glGetProgramInfoLog(p, sizeof log, nullptr, log);
    gl_api().glDeleteProgram(p);
    throw RenderError(std::string("shader link failed: ") + log);
  }
  return p;
}

}  // namespace cmasim::render
