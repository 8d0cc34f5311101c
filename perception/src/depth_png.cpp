#include "cmasim/perception/depth_png.hpp"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

namespace cmasim::perception {
namespace {

void append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void no_flush(png_structp) {}

// No C++ object with a destructor lives between setjmp and a longjmp.
const char* encode(int w, int h, const std::uint16_t* mm, std::vector<std::uint8_t>* out,
                   png_bytep* rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "out of memory";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return "libpng write error";
  }
  png_set_write_fn(png, out, append, no_flush);
  png_set_compression_level(png, 1);
  // No row filter: a depth frame's quantised millimetres repeat byte for byte, which deflate
  // finds best unfiltered. Against libpng's default (trying every filter on every row), measured
  // on perceived_room frames: 4.4 instead of 9.1 ms a frame, and 118 instead of 154 kB.
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 16,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_swap(png);  // PNG is big-endian; our samples are host (little-endian) order
  for (int y = 0; y < h; ++y)
    rows[y] = reinterpret_cast<png_bytep>(
        const_cast<std::uint16_t*>(mm + static_cast<std::size_t>(y) * w));
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return nullptr;
}

}  // namespace

void depth_to_mm(std::span<const float> z, std::span<std::uint16_t> mm) {
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double v = std::round(static_cast<double>(z[i]) * 1000.0);
    mm[i] = z[i] > 0.0f ? static_cast<std::uint16_t>(std::min(v, 65535.0)) : 0;
  }
}

void encode_png16(int w, int h, const std::uint16_t* mm, std::vector<std::uint8_t>& out) {
  out.clear();
  png_bytep* rows =
      static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * static_cast<std::size_t>(h)));
  if (rows == nullptr) throw std::runtime_error("out of memory encoding a depth PNG");
  const char* err = encode(w, h, mm, &out, rows);
  std::free(rows);
  if (err != nullptr) throw std::runtime_error(std::string("cannot encode a depth PNG: ") + err);
}

void write_png16(const OutputDir& dir, const std::string& name, int w, int h,
                 const std::uint16_t* mm, std::vector<std::uint8_t>& buffer) {
  encode_png16(w, h, mm, buffer);
  dir.write_atomically(
      name, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
}

std::vector<std::uint16_t> read_png16(const std::string& path, int& width, int& height) {
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (fp == nullptr) throw std::runtime_error("cannot open " + path);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  std::vector<std::uint16_t> out;
  if (png_image_begin_read_from_stdio(&image, fp) != 0) {
    image.format = PNG_FORMAT_LINEAR_Y;  // 16-bit grey, no gamma change for 16-bit input
    width = static_cast<int>(image.width);
    height = static_cast<int>(image.height);
    out.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    if (png_image_finish_read(&image, nullptr, out.data(), 0, nullptr) == 0) out.clear();
  }
  std::fclose(fp);
  png_image_free(&image);
  if (out.empty()) throw std::runtime_error("cannot read 16-bit PNG " + path);
  return out;
}

}  // namespace cmasim::perception
