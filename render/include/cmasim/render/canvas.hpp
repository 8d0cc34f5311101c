#pragma once
// Canvas: an image being drawn with Cairo (anti-aliased, text in DejaVu Sans), for the 2D
// pictures (charts, legends, titles). Coordinates are continuous image pixels: x right, y down,
// pixel (i, j) covers [i, i + 1) x [j, j + 1), so its centre is (i + 0.5, j + 0.5). Text sizes
// are font sizes in pixels (the em; 1 pt at 72 dpi). Cairo itself stays inside render/.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "cmasim/render/image.hpp"

namespace cmasim::render {

using Rgba = std::array<std::uint8_t, 4>;

inline constexpr Rgba kWhite{255, 255, 255, 255};
inline constexpr Rgba kInk{30, 30, 30, 255};  // the charts' default text and frame colour

enum class HAlign { Left, Center, Right };
// Top: the line's top (the font's ascent above the baseline) at y. Middle: digits and capitals
// centred on y. Baseline: the baseline at y.
enum class VAlign { Top, Middle, Baseline };

struct TextStyle {
  double size_px = 12.0;
  Rgba color = kInk;
  bool bold = false;
  HAlign h = HAlign::Left;
  VAlign v = VAlign::Top;
};

// Advance width of `text` in pixels (invalid UTF-8 is measured as drawn, as U+FFFD).
double text_width(std::string_view text, double size_px, bool bold = false);
// The height of one line of text (ascent + descent) at `size_px`.
double line_height(double size_px);
// `text` shortened with a trailing ellipsis to at most `max_width_px` (empty if not even "…"
// fits); unchanged when it fits.
std::string fit_text(std::string_view text, double max_width_px, double size_px, bool bold = false);

// Pays ahead what the first text of a process costs: fontconfig reads its configuration and
// Cairo opens both faces (about 6 ms here, 2026-12-24), so that a caller can do it on a spare
// core while a run goes on, or once before forking children that all draw. Thread-safe; never
// throws (a font that cannot load fails later, where it is drawn).
void prepare_text() noexcept;

class CairoCanvas;  // render/src/cairo_canvas.hpp

class Canvas {
 public:
  // A width x height image (each clamped to 1..32767, Cairo's limit) filled with `background`.
  Canvas(int width, int height, const Rgba& background = kWhite);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return image_.width; }
  int height() const { return image_.height; }
  void text(double x, double y, std::string_view text, const TextStyle& style);
  // Text turned 90 degrees counter-clockwise (reading upwards), centred on (x, y).
  void text_up(double x, double y, std::string_view text, const TextStyle& style);
  void fill_rect(double x, double y, double w, double h, const Rgba& color);
  // The picture so far (drawing may go on, and changes what the reference shows).
  const RgbaImage& image();
  // Ends the canvas and hands its picture over without a copy (a plot's image is megabytes);
  // nothing may be drawn afterwards (std::logic_error).
  RgbaImage take_image();

  CairoCanvas& cairo();  // for render/'s own drawing code

 private:
  RgbaImage image_;
  std::unique_ptr<CairoCanvas> cairo_;
};

}  // namespace cmasim::render
