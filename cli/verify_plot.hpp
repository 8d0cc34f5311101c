#pragma once
// PNG output of `cmasim verify`: a tiny raster canvas (lines, discs, rectangles, polygons, a
// 5x7 bitmap font), simple line charts, and the study's figures. Image y grows downwards; the
// drawing helpers for fields flip the field's y up. Files are written atomically.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/planner/verify/methods.hpp"
#include "cmasim/planner/verify/statistics.hpp"

namespace cmasim::cli {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return pixels_; }  // row-major, top row first
  Rgb get(int x, int y) const;
  void set(int x, int y, Rgb c);  // ignores points outside the canvas or the clip box
  void clip(int x0, int y0, int x1, int y1) { clip_ = {x0, y0, x1, y1}; }  // inclusive
  void unclip() { clip_ = {0, 0, width_ - 1, height_ - 1}; }
  void blit(const Canvas& other, int x, int y);  // copies `other` with its top-left at (x, y)
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);  // inclusive corners, any order
  void rect(int x0, int y0, int x1, int y1, Rgb c);       // outline
  void disc(double cx, double cy, double radius, Rgb c);
  // A segment `thickness` pixels wide; dashed when dash > 0 (on/off length in pixels).
  void line(double x0, double y0, double x1, double y1, Rgb c, double thickness = 1.0,
            double dash = 0.0);
  void fill_polygon(const std::vector<std::pair<double, double>>& points, Rgb c);
  // Text with the 5x7 font (lowercase drawn as capitals), top-left at (x, y), scaled up.
  void text(int x, int y, std::string_view s, Rgb c, int scale = 1);
  static int text_width(std::string_view s, int scale = 1) {
    return static_cast<int>(s.size()) * 6 * scale;
  }
  void text_vertical(int x, int y, std::string_view s, Rgb c, int scale = 1);  // bottom-up

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
  std::array<int, 4> clip_;
};

// Writes RGB8 PNG to `path` via a temporary file and rename. Returns false and sets `error`.
bool write_png(const std::string& path, const Canvas& canvas, std::string& error);

struct Series {
  std::string name;
  Rgb color;
  std::vector<double> x, y;    // points, joined by lines
  std::vector<double> lo, hi;  // optional error bars (same size as y)
  bool dashed = false;
};

// A line chart inside the pixel box (x, y, w, h): axes with "nice" ticks, labels, legend.
void draw_chart(Canvas& canvas, int x, int y, int w, int h, std::string_view title,
                std::string_view x_label, std::string_view y_label,
                const std::vector<Series>& series, bool integer_x);

// The colour every figure uses for a method.
Rgb method_color(planner::verify::Method m);

// Path length vs obstacle count per planner (left) and deviation from A* in % (right), like the
// paper's Fig. 10.
Canvas verify_figure(const std::vector<planner::verify::Summary>& summaries,
                     std::string_view title);

// One field with the grown obstacles and every method's path.
// The view box [view_lo, view_hi] (field cm) defaults to the whole field when empty.
Canvas field_figure(const planner::verify::InstanceResult& result,
                    const planner::verify::ProtocolOptions& options,
                    const std::vector<planner::verify::Method>& methods, std::string_view title,
                    planner::verify::Vec2 view_lo = planner::verify::Vec2::Zero(),
                    planner::verify::Vec2 view_hi = planner::verify::Vec2::Zero());

}  // namespace cmasim::cli
