#pragma once
// CairoCanvas: Cairo drawing on an RgbaImage. Cairo keeps premultiplied native-endian ARGB32;
// the canvas converts the image in on construction and back out in finish(), so callers see
// plain RGBA (opaque images stay exact). Text is set in DejaVu Sans (fonts-dejavu-core) through
// Cairo's toy font API, which fontconfig resolves; anti-aliasing is Cairo's default.
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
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
        if (a == 255) {  // opaque (nearly every pixel): premultiplying changes nothing
          row[x] = 0xFF000000u | (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
          continue;
        }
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
  void color(const std::array<std::uint8_t, 4>& rgba) {
    cairo_set_source_rgba(cr_, rgba[0] / 255.0, rgba[1] / 255.0, rgba[2] / 255.0, rgba[3] / 255.0);
  }
  // Draws `text` at the current point. Cairo stops drawing for good on invalid UTF-8, and names
  // come from user files: invalid bytes are shown as U+FFFD.
  void show_text(std::string_view text) {
    const std::string t = valid_utf8(text);
    cairo_show_text(cr_, t.c_str());
  }
  cairo_text_extents_t extents(std::string_view text) {
    const std::string t = valid_utf8(text);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, t.c_str(), &e);
    return e;
  }
  // `text` with every byte sequence that is not UTF-8 (or is a NUL) replaced by U+FFFD.
  static std::string valid_utf8(std::string_view in) {
    std::string out;
    out.reserve(in.size());
    for (std::size_t i = 0; i < in.size();) {
      const auto b = static_cast<unsigned char>(in[i]);
      const int n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
      bool ok = n > 0 && b != 0 && i + n <= in.size();
      std::uint32_t cp = n == 1 ? b : n == 2 ? (b & 31u) : n == 3 ? (b & 15u) : (b & 7u);
      for (int k = 1; ok && k < n; ++k) {
        const auto c = static_cast<unsigned char>(in[i + k]);
        ok = (c >> 6) == 2;
        cp = (cp << 6) | (c & 63u);
      }
      // Overlong forms, surrogates and code points beyond U+10FFFF are not UTF-8 either.
      if (ok && n > 1)
        ok = cp >= (n == 2   ? 0x80u
                    : n == 3 ? 0x800u
                             : 0x10000u) &&
             cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
      if (ok) {
        out.append(in.substr(i, static_cast<std::size_t>(n)));
        i += static_cast<std::size_t>(n);
      } else {
        out += "\xEF\xBF\xBD";
        ++i;
      }
    }
    return out;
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
        if (a == 255) {  // opaque: the divisions below would give the same bytes
          p[0] = static_cast<std::uint8_t>(v >> 16);
          p[1] = static_cast<std::uint8_t>(v >> 8);
          p[2] = static_cast<std::uint8_t>(v);
          p[3] = 255;
          continue;
        }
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
