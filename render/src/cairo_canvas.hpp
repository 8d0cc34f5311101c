#pragma once
// CairoCanvas: Cairo drawing on an RgbaImage, in place. Cairo keeps premultiplied native-endian
// ARGB32; the canvas converts the image's bytes to it on construction and back in finish(), so
// callers see plain RGBA (opaque images stay exact). Between the two the bytes are Cairo's: read
// the image only after finish(). Text is set in DejaVu Sans (fonts-dejavu-core) through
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
    // Cairo draws on the image's own bytes (an ARGB32 row is 4 bytes a pixel, as RGBA is), so a
    // canvas needs no second buffer: each is megabytes, and fresh memory costs page faults.
    if (cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, image.width) != 4 * image.width)
      throw std::runtime_error("cairo: unexpected row stride");
    to_cairo();
    surface_ = cairo_image_surface_create_for_data(image.rgba.data(), CAIRO_FORMAT_ARGB32,
                                                   image.width, image.height, 4 * image.width);
    cr_ = cairo_create(surface_);
    if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cairo: cannot draw");
  }
  ~CairoCanvas() {
    finish();  // the image is RGBA again, drawn or not
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  CairoCanvas(const CairoCanvas&) = delete;
  CairoCanvas& operator=(const CairoCanvas&) = delete;

  // The context, for drawing: the image's bytes are Cairo's again if finish() had turned them
  // back into RGBA.
  cairo_t* cr() {
    if (rgba_) {
      to_cairo();
      cairo_surface_mark_dirty(surface_);
    }
    return cr_;
  }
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
    cairo_show_text(cr(), t.c_str());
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
  // Turns the drawing back into the image's un-premultiplied RGBA (drawing may go on after).
  void finish() {
    if (rgba_) return;
    cairo_surface_flush(surface_);
    std::uint8_t* p = image_.rgba.data();
    for (std::size_t i = 0, n = image_.rgba.size(); i < n; i += 4) {
      std::uint32_t v;
      std::memcpy(&v, p + i, 4);
      const std::uint32_t a = v >> 24;
      if (a == 255) {  // opaque: the divisions below would give the same bytes
        p[i] = static_cast<std::uint8_t>(v >> 16);
        p[i + 1] = static_cast<std::uint8_t>(v >> 8);
        p[i + 2] = static_cast<std::uint8_t>(v);
        p[i + 3] = 255;
        continue;
      }
      const auto un = [a](std::uint32_t c) {
        return static_cast<std::uint8_t>(
            a == 0 ? 0 : std::min<std::uint32_t>(255, (c * 255 + a / 2) / a));
      };
      p[i] = un((v >> 16) & 255);
      p[i + 1] = un((v >> 8) & 255);
      p[i + 2] = un(v & 255);
      p[i + 3] = static_cast<std::uint8_t>(a);
    }
    rgba_ = true;
  }

 private:
  // The image's RGBA bytes, in place, as Cairo's premultiplied native-endian ARGB32.
  void to_cairo() {
    std::uint8_t* p = image_.rgba.data();
    for (std::size_t i = 0, n = image_.rgba.size(); i < n; i += 4) {
      const std::uint32_t a = p[i + 3];
      std::uint32_t v;
      if (a == 255) {  // opaque (nearly every pixel): premultiplying changes nothing
        v = 0xFF000000u | (std::uint32_t{p[i]} << 16) | (std::uint32_t{p[i + 1]} << 8) | p[i + 2];
      } else {
        const auto pm = [a](std::uint32_t c) { return (c * a + 127) / 255; };
        v = (a << 24) | (pm(p[i]) << 16) | (pm(p[i + 1]) << 8) | pm(p[i + 2]);
      }
      std::memcpy(p + i, &v, 4);
    }
    rgba_ = false;
  }

  RgbaImage& image_;
  bool rgba_ = true;  // the bytes are RGBA now (not Cairo's)
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace cmasim::render
