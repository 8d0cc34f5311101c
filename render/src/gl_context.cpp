// OSMesa context: one GL 3.3 core context, rebound to our own RGBA buffer.
#include "cmasim/render/gl_context.hpp"

#include "gl_api.hpp"

#include <cstdlib>
#include <string>

#include "cmasim/render/render_error.hpp"

namespace cmasim::render {

struct GlContext::Impl {
  OSMesaContext ctx = nullptr;
};

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
  // llvmpipe: zink crashes without a GPU and softpipe is 10-40x slower.
  setenv("GALLIUM_DRIVER", "llvmpipe", /*overwrite=*/0);
  // llvmpipe would otherwise cache compiled shaders in ~/.cache/mesa_shader_cache (found through
  // getpwuid, so HOME does not move it): nothing may be written outside the output folder.
  // Forced, not defaulted: the user's environment cannot turn the cache back on.
  setenv("MESA_SHADER_CACHE_DISABLE", "true", /*overwrite=*/1);
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl_->ctx = gl_api().OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->ctx == nullptr) {
    throw RenderError("cannot create an OSMesa OpenGL 3.3 core context (GALLIUM_DRIVER=" +
                      std::string(std::getenv("GALLIUM_DRIVER")) + ")");
  }
  bind(16, 16);
}

GlContext::~GlContext() {
  if (impl_->ctx != nullptr) gl_api().OSMesaDestroyContext(impl_->ctx);
}

void GlContext::bind(int width, int height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    throw RenderError("bad frame size " + std::to_string(width) + "x" + std::to_string(height));
  }
  const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4;
  const bool same = width == width_ && height == height_;
  if (buffer_.size() < bytes) buffer_.resize(bytes);
  if (same && gl_api().OSMesaGetCurrentContext() == impl_->ctx) return;
  if (!gl_api().OSMesaMakeCurrent(impl_->ctx, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    throw RenderError("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                      std::to_string(height));
  }
  gl_api().OSMesaPixelStore(OSMESA_Y_UP, 0);  // rows top-down in buffer_
  gl_api().glViewport(0, 0, width, height);
  width_ = width;
  height_ = height;
}

const char* GlContext::renderer_name() const {
  return reinterpret_cast<const char*>(gl_api().glGetString(GL_RENDERER));
}

}  // namespace cmasim::render
