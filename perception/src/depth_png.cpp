#include "cmasim/perception/depth_png.hpp"

#include <png.h>

#include <algorithm>
#include <array>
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
// `pixels`: 16-bit grey (host order) or 8-bit RGB rows, tightly packed.
const char* encode(int w, int h, const void* pixels, bool rgb8, std::vector<std::uint8_t>* out,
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
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), rgb8 ? 8 : 16,
               rgb8 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (!rgb8) png_set_swap(png);  // PNG is big-endian; our samples are host (little-endian) order
  const std::size_t row_bytes = static_cast<std::size_t>(w) * (rgb8 ? 3 : 2);
  for (int y = 0; y < h; ++y)
    rows[y] = const_cast<png_bytep>(static_cast<const png_byte*>(pixels) +
                                    static_cast<std::size_t>(y) * row_bytes);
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

namespace {

void encode_any(int w, int h, const void* pixels, bool rgb8, std::vector<std::uint8_t>& out) {
  out.clear();
  png_bytep* rows =
      static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * static_cast<std::size_t>(h)));
  if (rows == nullptr) throw std::runtime_error("out of memory encoding a depth PNG");
  const char* err = encode(w, h, pixels, rgb8, &out, rows);
  std::free(rows);
  if (err != nullptr) throw std::runtime_error(std::string("cannot encode a depth PNG: ") + err);
}

// Google's polynomial fit of the Turbo colour map (Mikhailov 2019), t in [0, 1]: dark blue,
// cyan, green, yellow, red; perceptually smoother than jet, and readable by most colour-blind
// viewers.
std::array<std::uint8_t, 3> turbo(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r =
      0.13572138 +
      t * (4.61539260 +
           t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g =
      0.09140261 +
      t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b =
      0.10667330 +
      t * (12.64194608 +
           t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  const auto byte = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return {byte(r), byte(g), byte(b)};
}

}  // namespace

void encode_png16(int w, int h, const std::uint16_t* mm, std::vector<std::uint8_t>& out) {
  encode_any(w, h, mm, false, out);
}

void depth_preview_rgb(std::span<const std::uint16_t> mm, double near_m, double far_m,
                       std::span<std::uint8_t> rgb) {
  const double span = far_m > near_m ? far_m - near_m : 1.0;
  for (std::size_t i = 0; i < mm.size() && 3 * i + 2 < rgb.size(); ++i) {
    // Near is red, far is blue: what is close stands out. Turbo's two ends are nearly black
    // (t = 0) and dark brown (t = 1); only 0.1 .. 0.95 is used, so that nothing reads as the
    // black of no return.
    const double t = (far_m - 1e-3 * static_cast<double>(mm[i])) / span;
    const std::array<std::uint8_t, 3> c = mm[i] == 0 ? std::array<std::uint8_t, 3>{0, 0, 0}
                                                     : turbo(0.1 + 0.85 * std::clamp(t, 0.0, 1.0));
    rgb[3 * i] = c[0];
    rgb[3 * i + 1] = c[1];
    rgb[3 * i + 2] = c[2];
  }
}

void write_depth_preview(const OutputDir& dir, const std::string& name, int w, int h,
                         const std::uint16_t* mm, double near_m, double far_m,
                         std::vector<std::uint8_t>& rgb, std::vector<std::uint8_t>& buffer) {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  rgb.resize(3 * n);
  depth_preview_rgb({mm, n}, near_m, far_m, rgb);
  encode_any(w, h, rgb.data(), true, buffer);
  dir.write_atomically(
      name, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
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
