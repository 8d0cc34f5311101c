// Canvas: an RgbaImage with a Cairo context on it (cairo_canvas.hpp), and text measurement.
#include "cmasim/render/canvas.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "cairo_canvas.hpp"

namespace cmasim::render {
namespace {

constexpr double kCapHeight = 0.729;  // DejaVu Sans: capitals and digits, in em

// Text metrics come from a 1 x 1 canvas: the same surface type and font options as drawing.
struct Meter {
  RgbaImage one;
  std::unique_ptr<CairoCanvas> canvas;
  Meter() {
    one.resize(1, 1);
    canvas = std::make_unique<CairoCanvas>(one);
  }
};
CairoCanvas& meter() {
  thread_local Meter m;
  return *m.canvas;
}

}  // namespace

double text_width(std::string_view text, double size_px, bool bold) {
  CairoCanvas& c = meter();
  c.font(size_px, bold);
  return c.extents(text).x_advance;
}

void prepare_text() noexcept {
  try {
    text_width("0.5 m", 12.0, false);
    text_width("0.5 m", 12.0, true);
  } catch (...) {
  }
}

double line_height(double size_px) {
  CairoCanvas& c = meter();
  c.font(size_px, false);
  cairo_font_extents_t fe;
  cairo_font_extents(c.cr(), &fe);
  return fe.ascent + fe.descent;
}

std::string fit_text(std::string_view text, double max_width_px, double size_px, bool bold) {
  if (text_width(text, size_px, bold) <= max_width_px) return std::string(text);
  const std::string valid = CairoCanvas::valid_utf8(text);
  // Drop whole UTF-8 sequences from the end until the rest and the ellipsis fit.
  std::size_t n = valid.size();
  while (n > 0) {
    do --n;
    while (n > 0 && (static_cast<unsigned char>(valid[n]) & 0xC0) == 0x80);
    const std::string s = valid.substr(0, n) + "\u2026";
    if (text_width(s, size_px, bold) <= max_width_px) return s;
  }
  return text_width("\u2026", size_px, bold) <= max_width_px ? "\u2026" : "";
}

Canvas::Canvas(int width, int height, const Rgba& background) {
  image_.resize(std::clamp(width, 1, 32767), std::clamp(height, 1, 32767));  // Cairo's limit
  for (std::size_t i = 0; i < image_.rgba.size(); i += 4)
    std::copy(background.begin(), background.end(), image_.rgba.begin() + i);
  cairo_ = std::make_unique<CairoCanvas>(image_);
}

Canvas::~Canvas() = default;

void Canvas::text(double x, double y, std::string_view text, const TextStyle& s) {
  CairoCanvas& cc = cairo();
  cairo_t* cr = cc.cr();
  cc.font(s.size_px, s.bold);
  const cairo_text_extents_t e = cc.extents(text);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double dx = s.h == HAlign::Left     ? 0.0
                    : s.h == HAlign::Center ? -e.x_advance / 2
                                            : -e.x_advance;
  const double dy = s.v == VAlign::Top      ? fe.ascent
                    : s.v == VAlign::Middle ? 0.5 * kCapHeight * s.size_px
                                            : 0.0;
  cc.color(s.color);
  cairo_move_to(cr, x + dx, y + dy);
  cc.show_text(text);
}

void Canvas::text_up(double x, double y, std::string_view text, const TextStyle& style) {
  cairo_t* cr = cairo().cr();
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -std::numbers::pi / 2);
  TextStyle s = style;
  s.h = HAlign::Center;
  s.v = VAlign::Middle;
  this->text(0.0, 0.0, text, s);
  cairo_restore(cr);
}

void Canvas::fill_rect(double x, double y, double w, double h, const Rgba& c) {
  CairoCanvas& cc = cairo();
  cc.color(c);
  cairo_rectangle(cc.cr(), x, y, w, h);
  cairo_fill(cc.cr());
}

CairoCanvas& Canvas::cairo() {
  if (!cairo_) throw std::logic_error("Canvas: drawing after take_image()");
  return *cairo_;
}

const RgbaImage& Canvas::image() {
  if (cairo_) cairo_->finish();
  return image_;
}

RgbaImage Canvas::take_image() {
  cairo_.reset();  // its destructor leaves the bytes RGBA
  return std::move(image_);
}

}  // namespace cmasim::render
