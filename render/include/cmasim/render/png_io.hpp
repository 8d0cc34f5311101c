#pragma once
// PNG files through libpng. Writing is atomic: a temporary file next to the target, renamed
// over it when complete, so a reader never sees half a frame.
#include <cstdint>
#include <string>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/render/image.hpp"

namespace cmasim::render {

// The zlib level of the plots (paths.png, flight.png, charts): flat colours and thin lines. On
// the 1000 x 800 paths plot of a 100-drone run, level 3 wrote a smaller file than level 6 (with
// the SUB filter write_png uses) in 40 % less time.
inline constexpr int kPlotZlibLevel = 3;

// Writes an 8-bit RGB file from RGBA rows (top-down; alpha is dropped) to `name` in `dir`
// (through `name.tmp`, created exclusively without following links, then renamed). zlib_level 1
// trades size for speed (~3x faster than 6). Throws RenderError.
void write_png(const OutputDir& dir, const std::string& name, int width, int height,
               const std::uint8_t* rgba, int zlib_level = 1);
// The same into the folder of `path`, opened as an OutputDir (its last component not a link).
void write_png(const std::string& path, int width, int height, const std::uint8_t* rgba,
               int zlib_level = 1);
inline void write_png(const std::string& path, const RgbaImage& image, int zlib_level = 1) {
  write_png(path, image.width, image.height, image.rgba.data(), zlib_level);
}
// The same PNG file's bytes, in memory (for MCAP image messages). Throws RenderError.
std::vector<std::uint8_t> encode_png(int width, int height, const std::uint8_t* rgba,
                                     int zlib_level = 1);
// Reads any PNG as 8-bit RGBA. Throws RenderError.
RgbaImage read_png(const std::string& path);

}  // namespace cmasim::render
