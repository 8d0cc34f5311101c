#pragma once
// One off-screen OpenGL 3.3 core context (OSMesa, llvmpipe), created once and rebound to a
// colour buffer of any size. No display is needed. Creating it sets GALLIUM_DRIVER=llvmpipe
// unless the variable is already set.
#include <cstdint>
#include <memory>
#include <vector>

namespace cmasim::render {

class GlContext {
 public:
  GlContext();  // throws RenderError if no context can be made
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes the context current on a width x height RGBA buffer (reallocated only on growth)
  // and sets the viewport to it.
  void bind(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  // The colour buffer, rows top-down; valid after glFinish().
  const std::uint8_t* color() const { return buffer_.data(); }
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const char* renderer_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace cmasim::render
