#pragma once
// 2D charts drawn into an RgbaImage (no GL): a plot box with axes in data units ("nice" ticks,
// grid, tick labels, axis labels with units, title) and data drawn through it: polylines (solid
// or dashed, the dash phase carried along the whole line), filled polygons, markers and error
// bars, all clipped to the plot box; and legends. Data y grows upwards, image y downwards.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "cmasim/render/image.hpp"

namespace cmasim::render {

using Rgba = std::array<std::uint8_t, 4>;

struct PixelBox {
  int x = 0, y = 0;  // top-left pixel
  int width = 0, height = 0;
};

struct ChartSpec {
  std::string title;                                      // above the plot (empty: none)
  std::string x_label, y_label;                           // with units, e.g. "x [cm]"
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;  // the data range shown
  bool equal_aspect = false;  // one data unit as long on both axes (fields, maps)
  bool integer_x = false;     // x ticks at whole numbers only (counts)
  int text_scale = 1;         // tick and axis labels
  int title_scale = 2;
  Rgba background{255, 255, 255, 255};  // inside the plot box
  Rgba grid{228, 228, 228, 255};
  Rgba ink{30, 30, 30, 255};  // frame, ticks and labels
};

struct ChartMargins {
  int left = 0, top = 0, right = 0, bottom = 0;  // pixels between the box and the plot box
};
// The margins a Chart of `spec` leaves around its plot box (to size an image beforehand).
ChartMargins chart_margins(const ChartSpec& spec);

enum class Marker { None, Disc, Circle, Square, Cross };

struct LineStyle {
  Rgba color{0, 0, 0, 255};
  int thickness_px = 2;
  double dash_px = 0.0;  // > 0: dashes and gaps of this length
  Marker marker = Marker::None;
  int marker_radius_px = 3;
};

struct LegendEntry {
  std::string text;
  LineStyle style;  // a line sample (when thickness_px > 0) and the marker
};

// A "nice" tick step (1, 2 or 5 times a power of ten) giving at most `max_intervals` intervals.
double tick_step(double span, int max_intervals);
// `value` with as many decimals as `step` needs; never "-0".
std::string tick_label(double value, double step);
// Widens [lo, hi] outwards to whole tick steps; an empty span becomes lo - 0.5 .. hi + 0.5.
void round_out_to_ticks(double& lo, double& hi, int max_intervals);

// Legend: one row per entry, a line sample then the text, on a white box with a grey border.
PixelBox legend_size(const std::vector<LegendEntry>& entries, int text_scale = 1);
void draw_legend(RgbaImage& image, int x, int y, const std::vector<LegendEntry>& entries,
                 int text_scale = 1, const Rgba& ink = {30, 30, 30, 255});

class Chart {
 public:
  // Draws the plot's background, grid, ticks, labels, title and frame inside `box`. With
  // equal_aspect the plot box shrinks to the data's shape, anchored top-left.
  Chart(RgbaImage& image, const PixelBox& box, const ChartSpec& spec);

  const PixelBox& plot_box() const { return plot_; }  // the frame's pixels, inclusive
  double pixels_per_x() const { return ppx_; }
  double pixels_per_y() const { return ppy_; }
  Eigen::Vector2d to_px(const Eigen::Vector2d& p) const;

  void polyline(const std::vector<Eigen::Vector2d>& pts, const LineStyle& style,
                bool closed = false);
  void polygon(const std::vector<Eigen::Vector2d>& pts, const Rgba& fill);
  void marker(const Eigen::Vector2d& p, const LineStyle& style);
  // Vertical bar lo..hi at x with short whiskers.
  void error_bar(double x, double lo, double hi, const Rgba& color, int whisker_px = 3);
  // Redraws the frame (after data that may have covered it).
  void frame();
  // A legend in the plot's top-left corner.
  void legend(const std::vector<LegendEntry>& entries);

 private:
  void segment(Eigen::Vector2d a, Eigen::Vector2d b, const LineStyle& style, double& phase);
  RgbaImage& img_;
  ChartSpec spec_;
  PixelBox plot_;
  double ppx_ = 1.0, ppy_ = 1.0;
};

}  // namespace cmasim::render
