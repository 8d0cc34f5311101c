#pragma once
// PNG files through libpng. Writing is atomic: a temporary file next to the target, renamed
// over it when complete, so a reader never sees half a frame.
#include <cstdint>
#include <string>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/render/image.hpp"

namespace cmasim::render {

// How a PNG is compressed: the zlib level (1 trades size for speed, ~3x faster than 6) and the
// row filter. An int converts to that level with the SUB filter.
struct PngEncoding {
  // Sub: each byte minus its left neighbour, for rendered frames (shading changes a little from
  // pixel to pixel). None: the bytes as they are, for plots (flat colours, thin lines), where a
  // filter only turns long runs of one colour into noise for zlib.
  enum class Filter { Sub, None };
  constexpr PngEncoding(int level = 1, Filter f = Filter::Sub) : zlib_level(level), filter(f) {}
  int zlib_level;
  Filter filter;
};

// The plots (paths.png, flight.png, charts). Measured on the 1000 x 800 paths plot of a 10-drone
// run (2026-12-24): level 3 unfiltered wrote 226 kB in 10.0 ms, level 3 with SUB 272 kB in
// 11.9 ms, level 6 with SUB 273 kB in 19.8 ms.
inline constexpr PngEncoding kPlotPng{3, PngEncoding::Filter::None};

// Writes an 8-bit RGB file from RGBA rows (top-down; alpha is dropped) to `name` in `dir`
// (through `name.tmp`, created exclusively without following links, then renamed). Throws
// RenderError.
void write_png(const OutputDir& dir, const std::string& name, int width, int height,
               const std::uint8_t* rgba, PngEncoding encoding = {});
// The same into the folder of `path`, opened as an OutputDir (its last component not a link).
void write_png(const std::string& path, int width, int height, const std::uint8_t* rgba,
               PngEncoding encoding = {});
inline void write_png(const std::string& path, const RgbaImage& image, PngEncoding encoding = {}) {
  write_png(path, image.width, image.height, image.rgba.data(), encoding);
}
// The same PNG file's bytes, in memory (for MCAP image messages). Throws RenderError.
std::vector<std::uint8_t> encode_png(int width, int height, const std::uint8_t* rgba,
                                     PngEncoding encoding = {});
// Reads any PNG as 8-bit RGBA. Throws RenderError.
RgbaImage read_png(const std::string& path);

}  // namespace cmasim::render
