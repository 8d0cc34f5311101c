#include "verify_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

namespace cmasim::cli {
namespace {

namespace v = planner::verify;
using render::LegendEntry;
using render::LineStyle;
using render::Marker;
using render::Rgba;

using render::kInk;
constexpr Rgba kGrown{200, 200, 200, 255};
constexpr Rgba kSquare{90, 90, 90, 255};
constexpr Rgba kStart{0, 170, 0, 255};
constexpr Rgba kGoal{220, 0, 0, 255};
constexpr double kText = 13.0, kTitle = 16.0;  // font sizes [px]

// A path point in contact: a magenta cross, a colour no planner has.
const LineStyle kContactMark{{230, 0, 230, 255}, 0, 0.0, Marker::Cross, 5};

// The points of a path in contact with an obstacle (v::in_contact, what contact_ticks counts).
std::vector<v::Vec2> contact_points(const v::InstanceResult& r, const v::MethodResult& m,
                                    const v::ProtocolOptions& o) {
  std::vector<v::Vec2> out;
  for (const v::Vec2& q : m.path_F)
    for (const planner::grid2d::Square& s : r.instance.squares)
      if (v::in_contact(q, {s.center_F, v::Vec2(s.half, s.half)}, o.clearance)) {
        out.push_back(q);
        break;
      }
  return out;
}

std::string name(v::Method m) {
  return std::string(v::to_string(m));
}

// Data range of the points and their bars, with 5% headroom, rounded out to ticks.
void y_range(const std::vector<std::vector<double>>& values, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const auto& vs : values)
    for (const double x : vs) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  render::round_out_to_ticks(lo, hi, 6);
}

// A chart of mean with min..max bars per obstacle count; series offset a little in x so their
// bars do not hide each other.
using Points = CountSeries;

void draw_counts_chart(render::Canvas& canvas, const render::PixelBox& box, std::string title,
                       std::string y_label, const std::vector<Points>& series) {
  std::vector<std::vector<double>> values;
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const Points& p : series) {
    values.push_back(p.lo);
    values.push_back(p.hi);
    for (const double x : p.x) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
  }
  if (!std::isfinite(x_lo)) x_lo = x_hi = 1.0;
  render::ChartSpec spec;
  spec.title = std::move(title);
  spec.x_label = "number of obstacles";
  spec.y_label = std::move(y_label);
  spec.x_lo = x_lo - 0.4;
  spec.x_hi = x_hi + 0.4;
  y_range(values, spec.y_lo, spec.y_hi);
  spec.integer_x = true;
  spec.text_px = kText;
  spec.title_px = kTitle;
  render::Chart chart(canvas, box, spec);
  const double spread = 0.04;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Points& p = series[k];
    const LineStyle& style = p.style;
    const double off = spread * (static_cast<double>(k) - 0.5 * (series.size() - 1));
    std::vector<Eigen::Vector2d> line;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      line.emplace_back(p.x[i] + off, p.mean[i]);
      chart.error_bar(p.x[i] + off, p.lo[i], p.hi[i], style.color);
    }
    chart.polyline(line, style);
  }
  chart.frame();
}

}  // namespace

LineStyle method_style(v::Method m) {
  // Indexed by Method (kAllMethods order): the optimizations-off variants are dashed and hollow.
  static const LineStyle kStyles[] = {
      {{214, 39, 40, 255}, 2, 0.0, Marker::Disc, 3},     // cma
      {{255, 127, 14, 255}, 2, 6.0, Marker::Circle, 4},  // cma-raw
      {{31, 119, 180, 255}, 2, 0.0, Marker::Disc, 3},    // cma-paper
      {{23, 190, 207, 255}, 2, 6.0, Marker::Circle, 4},  // cma-paper-raw
      {{44, 160, 44, 255}, 2, 0.0, Marker::Square, 3},   // astar
      {{148, 103, 189, 255}, 2, 0.0, Marker::Cross, 4},  // thetastar
      {{0, 0, 0, 255}, 2, 0.0, Marker::Disc, 2},         // optimum
  };
  static_assert(std::size(kStyles) == v::kAllMethods.size());
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(kStyles) ? kStyles[i] : LineStyle{};
}

render::RgbaImage counts_figure(std::string_view title, const CountChart& left,
                                const CountChart& right, const std::vector<LegendEntry>& legend,
                                const std::string& legend_title) {
  constexpr int kWidth = 1400, kHeight = 600, kChartW = 590, kTop = 40;
  render::Canvas canvas(kWidth, kHeight);
  canvas.text(kWidth / 2.0, 10.0, render::fit_text(title, kWidth - 20.0, 1.2 * kTitle, true),
              {1.2 * kTitle, kInk, true, render::HAlign::Center, render::VAlign::Top});
  draw_counts_chart(canvas, {0, kTop, kChartW, kHeight - kTop}, left.title, left.y_label,
                    left.series);
  draw_counts_chart(canvas, {kChartW, kTop, kChartW, kHeight - kTop}, right.title, right.y_label,
                    right.series);
  canvas.text(2 * kChartW + 10, kTop + 40, legend_title, {kText, kInk, true});
  render::draw_legend(canvas, 2 * kChartW + 10, kTop + 60, legend, kText, kInk);
  return canvas.take_image();
}

render::RgbaImage verify_figure(const std::vector<v::Summary>& summaries, std::string_view title) {
  std::vector<Points> lengths, deviations;
  std::vector<LegendEntry> legend;
  for (const v::Method m : v::kAllMethods) {
    Points l{name(m), method_style(m), {}, {}, {}, {}}, d = l;
    for (const v::Summary& s : summaries) {
      if (s.method != m) continue;
      if (s.length.count > 0) {
        l.x.push_back(s.obstacles);
        l.mean.push_back(s.length.mean);
        l.lo.push_back(s.length.min);
        l.hi.push_back(s.length.max);
      }
      if (s.vs_astar.count > 0) {
        d.x.push_back(s.obstacles);
        d.mean.push_back(s.vs_astar.mean);
        d.lo.push_back(s.vs_astar.min);
        d.hi.push_back(s.vs_astar.max);
      }
    }
    lengths.push_back(std::move(l));
    if (m != v::Method::AStar) deviations.push_back(std::move(d));
    legend.push_back(
        {name(m) + (m == v::Method::AStar ? " (reference, 0%)" : ""), method_style(m)});
  }
  return counts_figure(
      title, {"path length (mean, min..max)", "path length [cm]", std::move(lengths)},
      {"deviation from A* (mean, min..max)", "deviation from A* [%]", std::move(deviations)},
      legend, "planner");
}

render::RgbaImage field_figure(const std::vector<FieldPanel>& panels, const v::ProtocolOptions& o,
                               const std::vector<v::Method>& methods, int width) {
  // Layout first: each panel's chart height follows from its view's aspect ratio.
  struct Layout {
    render::ChartSpec spec;
    int chart_h = 0;
    std::vector<LegendEntry> legend;
  };
  std::vector<Layout> layouts;
  int height = 0;
  for (const FieldPanel& p : panels) {
    if (p.result == nullptr) continue;
    Layout l;
    v::Vec2 lo = p.view_lo, hi = p.view_hi;
    if (!((hi - lo).array() > 0).all()) {
      // The whole field, and every path however far it strays outside (a few cm of margin).
      lo.setZero();
      hi = v::Vec2(o.field_width, o.field_height);
      for (const v::Method m : methods)
        for (const v::Vec2& q : p.result->get(m).path_F)
          if (q.allFinite()) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      const v::Vec2 field(o.field_width, o.field_height);
      if (lo != v::Vec2::Zero() || hi != field) {
        const double margin = 0.02 * std::max(hi.x() - lo.x(), hi.y() - lo.y());
        lo -= v::Vec2::Constant(margin);
        hi += v::Vec2::Constant(margin);
      }
    }
    l.spec.title = p.title;
    l.spec.x_label = "x [cm]";
    l.spec.y_label = "y [cm]";
    l.spec.x_lo = lo.x();
    l.spec.x_hi = hi.x();
    l.spec.y_lo = lo.y();
    l.spec.y_hi = hi.y();
    l.spec.equal_aspect = true;
    l.spec.text_px = kText;
    l.spec.title_px = kTitle;
    const render::ChartMargins m = render::chart_margins(l.spec);
    const double plot_w = width - m.left - m.right - 1;
    l.chart_h = m.top + m.bottom + 2 +
                static_cast<int>(std::ceil(plot_w * (hi.y() - lo.y()) / (hi.x() - lo.x())));
    bool any_contact = false;
    for (const v::Method m : methods) {
      const v::MethodResult& r = p.result->get(m);
      char buf[32] = "did not arrive";
      if (r.reached) std::snprintf(buf, sizeof buf, "%.2f cm", r.length);
      LineStyle style = method_style(m);
      style.marker = Marker::None;  // as drawn: a marker per CMA tick would hide the line
      // A path through an obstacle is no path: its length is not comparable, and it says so.
      const bool contact = !contact_points(*p.result, r, o).empty();
      any_contact = any_contact || contact;
      l.legend.push_back({name(m) + (contact ? " (contacts)" : ""), style, buf});
    }
    l.legend.push_back({"start", {kStart, 0, 0.0, Marker::Disc, 4}});
    l.legend.push_back({"goal", {kGoal, 0, 0.0, Marker::Disc, 4}});
    l.legend.push_back({"obstacle", {kSquare, 0, 0.0, Marker::Square, 4}});
    l.legend.push_back({"grown by the clearance", {kGrown, 0, 0.0, Marker::Square, 4}});
    if (any_contact) l.legend.push_back({"path point inside a grown obstacle", kContactMark});
    height += l.chart_h + render::legend_size(l.legend, kText).height + 16;
    layouts.push_back(std::move(l));
  }
  render::Canvas canvas(width, std::max(1, height));
  int y = 0;
  std::size_t k = 0;
  for (const FieldPanel& p : panels) {
    if (p.result == nullptr) continue;
    const Layout& l = layouts[k++];
    render::Chart chart(canvas, {0, y, width, l.chart_h}, l.spec);
    for (const planner::grid2d::ConvexPolygon& g : v::grown_obstacles(p.result->instance, o))
      chart.polygon(g.vertices_F, kGrown);
    for (const v::Square& s : p.result->instance.squares) {
      const v::Vec2 c = s.center_F;
      chart.polygon({c + v::Vec2(-s.half, -s.half), c + v::Vec2(s.half, -s.half),
                     c + v::Vec2(s.half, s.half), c + v::Vec2(-s.half, s.half)},
                    kSquare);
    }
    for (std::size_t i = 0; i < methods.size(); ++i) {
      chart.polyline(p.result->get(methods[i]).path_F, l.legend[i].style);
    }
    // Contacts over every path, so that no other path's line hides one.
    for (const v::Method m : methods)
      for (const v::Vec2& q : contact_points(*p.result, p.result->get(m), o))
        chart.marker(q, kContactMark);
    chart.marker(p.result->instance.start_F, {kStart, 0, 0.0, Marker::Disc, 5});
    chart.marker(p.result->instance.goal_F, {kGoal, 0, 0.0, Marker::Disc, 5});
    chart.frame();
    render::draw_legend(canvas, chart.plot_box().x, y + l.chart_h, l.legend, kText, kInk);
    y += l.chart_h + render::legend_size(l.legend, kText).height + 16;
  }
  return canvas.take_image();
}

}  // namespace cmasim::cli
