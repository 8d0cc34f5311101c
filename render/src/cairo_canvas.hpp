#pragma once
// CairoCanvas: Cairo drawing on an RgbaImage. Cairo keeps premultiplied native-endian ARGB32;
// the canvas converts the image in on construction and back out in finish(), so callers see
// plain RGBA (opaque images stay exact). Text is set in DejaVu Sans (fonts-dejavu-core) through
// Cairo's toy font API, which fontconfig resolves; anti-aliasing is Cairo's default.
#include <cairo.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "cmasim/render/image.hpp"

namespace cmasim::render {

class CairoCanvas {
 public:
  explicit CairoCanvas(RgbaImage& image) : image_(image) {
    stride_ = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, image.width);
    pixels_.resize(static_cast<std::size_t>(stride_) * static_cast<std::size_t>(image.height));
    for (int y = 0; y < image.height; ++y) {
      auto* row =
          reinterpret_cast<std::uint32_t*>(pixels_.data() + static_cast<std::size_t>(y) * stride_);
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = image.at(x, y);
        const std::uint32_t a = p[3];
        const auto pm = [a](std::uint32_t c) { return (c * a + 127) / 255; };
        row[x] = (a << 24) | (pm(p[0]) << 16) | (pm(p[1]) << 8) | pm(p[2]);
      }
    }
    surface_ = cairo_image_surface_create_for_data(pixels_.data(), CAIRO_FORMAT_ARGB32, image.width,
                                                   image.height, stride_);
    cr_ = cairo_create(surface_);
    if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cairo: cannot draw");
  }
  ~CairoCanvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  CairoCanvas(const CairoCanvas&) = delete;
  CairoCanvas& operator=(const CairoCanvas&) = delete;

  cairo_t* cr() { return cr_; }
  void font(double size_px, bool bold) {
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size_px);
  }
  // Copies the drawing back into the image (un-premultiplied RGBA).
  void finish() {
    cairo_surface_flush(surface_);
    for (int y = 0; y < image_.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(
          pixels_.data() + static_cast<std::size_t>(y) * stride_);
      for (int x = 0; x < image_.width; ++x) {
        const std::uint32_t v = row[x], a = v >> 24;
        std::uint8_t* p = image_.at(x, y);
        const auto un = [a](std::uint32_t c) {
          return static_cast<std::uint8_t>(
              a == 0 ? 0 : std::min<std::uint32_t>(255, (c * 255 + a / 2) / a));
        };
        p[0] = un((v >> 16) & 255);
        p[1] = un((v >> 8) & 255);
        p[2] = un(v & 255);
        p[3] = static_cast<std::uint8_t>(a);
      }
    }
  }

 private:
  RgbaImage& image_;
  int stride_ = 0;
  std::vector<unsigned char> pixels_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace cmasim::render
