#pragma once
// 2D charts drawn with Cairo on a Canvas (no GL), anti-aliased, text in DejaVu Sans: a plot box
// with axes in data units ("nice" ticks or named categories, grid, tick labels, axis labels with
// units, title) and data drawn through it: polylines (solid or dashed, the dash phase carried
// along the whole line), filled polygons, markers and error bars, all clipped to the inside of
// the frame; and legends. Data y grows upwards, image y downwards.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "cmasim/render/canvas.hpp"

namespace cmasim::render {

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
  // Non-empty: a category axis, ticks at x = 1..n labelled with these (shortened with "…" to
  // fit their slot) instead of numbers; x_lo, x_hi as given (e.g. 0.5, n + 0.5).
  std::vector<std::string> x_categories;
  double text_px = 12.0;   // font size of tick and axis labels [px]
  double title_px = 15.0;  // font size of the title (bold) [px]
  int min_left_px = 0;     // the left margin is at least this [px] (lines up stacked charts)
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
  double thickness_px = 2.0;  // line width; 0: markers only
  double dash_px = 0.0;       // > 0: dashes and gaps of this length
  Marker marker = Marker::None;
  double marker_radius_px = 3.0;
  // Cairo's fast anti-aliasing: 4x faster strokes (1000 random walks of 600 points: 368 against
  // 1443 ms), but near-horizontal thin lines get visible steps. For charts of so many lines
  // (kDenseLines) that no single one can be followed, where the strokes are most of the time.
  bool fast_antialias = false;
};

// From this many data lines in one chart on, they are drawn with fast_antialias.
inline constexpr int kDenseLines = 200;

struct LegendEntry {
  std::string text;
  LineStyle style;      // a line sample (when thickness_px > 0) and the marker
  std::string value{};  // optional second column, right-aligned (e.g. "221.35 cm")
};

// A "nice" tick step (1, 2 or 5 times a power of ten) giving at most `max_intervals` intervals.
double tick_step(double span, int max_intervals);
// `value` with as many decimals as `step` needs; never "-0".
std::string tick_label(double value, double step);
// Widens [lo, hi] outwards to whole tick steps; an empty span becomes lo - 0.5 .. hi + 0.5.
void round_out_to_ticks(double& lo, double& hi, int max_intervals);

// Legend: one row per entry, a line sample, the text and the value column, on a white box with a
// grey border. legend_size's x, y are 0.
PixelBox legend_size(const std::vector<LegendEntry>& entries, double text_px = 12.0);
void draw_legend(Canvas& canvas, int x, int y, const std::vector<LegendEntry>& entries,
                 double text_px = 12.0, const Rgba& ink = kInk);

// The entries in one row, without a box (e.g. beside a title): the row's width, and the row
// drawn from x with its middle at y.
double legend_row_width(const std::vector<LegendEntry>& entries, double text_px = 12.0);
void draw_legend_row(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries,
                     double text_px = 12.0, const Rgba& ink = kInk);

class Chart {
 public:
  // Draws the plot's background, grid, ticks, labels, title and frame inside `box`. With
  // equal_aspect the plot box shrinks to the data's shape, anchored top-left.
  Chart(Canvas& canvas, const PixelBox& box, const ChartSpec& spec);

  // The frame's pixels, inclusive: the frame is the 1 px line through the outermost ones.
  const PixelBox& plot_box() const { return plot_; }
  double pixels_per_x() const { return ppx_; }
  double pixels_per_y() const { return ppy_; }
  // Canvas coordinates of a data point: (x_lo, y_lo) is the centre of the frame's bottom-left
  // pixel, (x_hi, y_hi) that of its top-right one.
  Eigen::Vector2d to_px(const Eigen::Vector2d& p) const;

  void polyline(const std::vector<Eigen::Vector2d>& pts, const LineStyle& style,
                bool closed = false);
  void polygon(const std::vector<Eigen::Vector2d>& pts, const Rgba& fill);
  void marker(const Eigen::Vector2d& p, const LineStyle& style);
  // Vertical bar lo..hi at x with short whiskers.
  void error_bar(double x, double lo, double hi, const Rgba& color, double whisker_px = 3.0);
  // Redraws the frame (after data that may have covered it).
  void frame();
  // A legend inside the plot, in the chart's text size: (fx, fy) in [0, 1] place it from the
  // top-left corner (0, 0) to the bottom-right one (1, 1), inset from the frame.
  void legend(const std::vector<LegendEntry>& entries, double fx = 0.0, double fy = 0.0);

 private:
  void clip_to_inside();  // cairo_save, then clips to the inside of the frame
  Canvas& canvas_;
  ChartSpec spec_;
  PixelBox plot_;
  double ppx_ = 1.0, ppy_ = 1.0;
};

}  // namespace cmasim::render
