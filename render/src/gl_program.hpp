#pragma once
// Shader program helpers. Needs a current GL context.
#include "gl_api.hpp"

namespace cmasim::render {

// Compiles and links a vertex + fragment shader; throws RenderError with the GL log.
GLuint build_program(const char* vertex_src, const char* fragment_src);

}  // namespace cmasim::render
