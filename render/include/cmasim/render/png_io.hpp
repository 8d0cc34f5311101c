#pragma once
// PNG files through libpng. Writing is atomic: a temporary file next to the target, renamed
// over it when complete, so a reader never sees half a frame.
#include <cstdint>
#include <string>

#include "cmasim/engine/atomic_file.hpp"
#include "cmasim/render/image.hpp"

namespace cmasim::render {

// Writes 8-bit RGBA, rows top-down, to `name` in `dir` (through `name.tmp`, created
// exclusively without following links, then renamed). zlib_level 1 trades size for speed (~3x
// faster than 6). Throws RenderError.
void write_png(const OutputDir& dir, const std::string& name, int width, int height,
               const std::uint8_t* rgba, int zlib_level = 1);
// The same into the folder of `path`, opened as an OutputDir (its last component not a link).
void write_png(const std::string& path, int width, int height, const std::uint8_t* rgba,
               int zlib_level = 1);
inline void write_png(const std::string& path, const RgbaImage& image, int zlib_level = 1) {
  write_png(path, image.width, image.height, image.rgba.data(), zlib_level);
}
// Reads any PNG as 8-bit RGBA. Throws RenderError.
RgbaImage read_png(const std::string& path);

}  // namespace cmasim::render
