// flight.png: speed, |a| and obstacle clearance over time, drawn with the 2D chart code.
#include "cmasim/render/flight_plot.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/renderer.hpp"

namespace cmasim::render {
namespace {

Rgba to_color(const Eigen::Vector3f& c) {
  auto b = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return {b(c.x()), b(c.y()), b(c.z()), 255};
}

enum class Field { Speed, Accel, Clearance };

float value(const FlightPoint& p, Field f) {
  switch (f) {
    case Field::Speed:
      return p.speed;
    case Field::Accel:
      return p.accel;
    case Field::Clearance:
      return p.clearance;
  }
  return 0.0f;
}

// The 99th percentile of |a| over all points: spikes (contacts, take-off) would otherwise
// flatten every line; they are clipped at the top of the chart.
double accel_top(const FlightTrace& s) {
  std::vector<float> all;
  for (const std::vector<FlightPoint>& drone : s.drones)
    for (const FlightPoint& p : drone)
      if (std::isfinite(p.accel)) all.push_back(p.accel);
  if (all.empty()) return 1.0;
  const std::size_t k = std::min(all.size() - 1, static_cast<std::size_t>(0.99 * all.size()));
  std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
  return std::max(0.1, 1.2 * static_cast<double>(all[k]));
}

}  // namespace

RgbaImage draw_flight_plot(const WorldSpec& spec, const FlightTrace& trace, int width, int height) {
  width = std::clamp(width, 200, 8192);
  height = std::clamp(height, 240, 8192);
  Canvas canvas(width, height);
  // 12 px labels at the default 1000 x 900, scaled with the picture.
  const double text = std::max(9.0, 12.0 * std::min(width / 1000.0, height / 900.0));
  const int nd =
      std::min(static_cast<int>(trace.drones.size()), static_cast<int>(spec.drones.size()));

  double t_end = 1.0, vmax = 0.0, c_lo = 0.0;
  for (int d = 0; d < nd; ++d) {
    if (!trace.drones[static_cast<std::size_t>(d)].empty())
      t_end = std::max(t_end, double(trace.drones[static_cast<std::size_t>(d)].back().t));
    for (const FlightPoint& p : trace.drones[static_cast<std::size_t>(d)])
      if (std::isfinite(p.clearance)) c_lo = std::min(c_lo, double(p.clearance));
  }
  for (const CommunitySpec& c : spec.communities) vmax = std::max(vmax, c.planner.vmax);
  double v_hi = std::max(vmax, 0.1);
  for (int d = 0; d < nd; ++d)
    for (const FlightPoint& p : trace.drones[static_cast<std::size_t>(d)])
      v_hi = std::max(v_hi, double(p.speed));

  struct Panel {
    Field field;
    const char* label;
    double lo, hi;
  };
  const Panel panels[3] = {
      {Field::Speed, "speed [m/s]", 0.0, 1.1 * v_hi},
      {Field::Accel, "|a| [m/s\u00b2]", 0.0, accel_top(trace)},
      {Field::Clearance, "obstacle clearance [m]", c_lo, trace.clearance_range},
  };
  const int panel_h = height / 3;
  // One left margin for all three, so that their time axes line up.
  int left = 0;
  for (const Panel& pn : panels) {
    ChartSpec cs;
    cs.y_lo = pn.lo;
    cs.y_hi = pn.hi;
    cs.text_px = text;
    left = std::max(left, chart_margins(cs).left);
  }
  const Rgba grey{110, 110, 110, 255};
  const double lw = std::max(1.0, text / 10.0), dash = 0.6 * text;
  for (int k = 0; k < 3; ++k) {
    const Panel& pn = panels[k];
    ChartSpec cs;
    if (k == 0) cs.title = "flight: " + spec.name;
    cs.x_label = k == 2 ? "t [s]" : "";
    cs.y_label = pn.label;
    cs.x_lo = 0.0;
    cs.x_hi = t_end;
    cs.y_lo = pn.lo;
    cs.y_hi = pn.hi;
    cs.text_px = text;
    cs.title_px = 1.35 * text;
    cs.min_left_px = left;
    Chart chart(canvas, {0, k * panel_h, width, panel_h}, cs);
    std::vector<Eigen::Vector2d> line;
    for (int d = 0; d < nd; ++d) {
      const Rgba color =
          to_color(community_color(spec.drones[static_cast<std::size_t>(d)].community));
      line.clear();
      auto flush = [&] {
        if (line.size() >= 2) {
          LineStyle style{color, lw};
          style.fast_antialias = nd >= kDenseLines;
          chart.polyline(line, style);
        }
        line.clear();
      };
      for (const FlightPoint& p : trace.drones[static_cast<std::size_t>(d)]) {
        float v = value(p, pn.field);
        // Beyond the clearance range nothing is near: the line runs along the top.
        if (pn.field == Field::Clearance && !std::isfinite(v)) v = static_cast<float>(pn.hi);
        if (!std::isfinite(v)) {
          flush();
          continue;
        }
        line.emplace_back(p.t, v);
      }
      flush();
    }
    if (pn.field == Field::Speed && vmax > 0.0)
      chart.polyline({{0.0, vmax}, {t_end, vmax}}, {grey, lw, dash});
    if (pn.field == Field::Clearance) chart.polyline({{0.0, 0.0}, {t_end, 0.0}}, {grey, lw, dash});
    chart.frame();
    if (k == 0) {
      std::vector<LegendEntry> legend;
      for (std::size_t c = 0; c < spec.communities.size() && c < 12; ++c)
        legend.push_back(
            {spec.communities[c].name, {to_color(community_color(static_cast<int>(c))), 2.0 * lw}});
      legend.push_back({"vmax", {grey, lw, dash}});
      // In the title's row, right-aligned, when it fits beside the title; else in the chart.
      const double row = legend_row_width(legend, text);
      if (row + 0.5 * text <= 0.5 * (width - text_width(cs.title, cs.title_px, true)) - 2 * text)
        draw_legend_row(canvas, width - 0.5 * text - row, 0.4 * text + 0.6 * cs.title_px, legend,
                        text);
      else
        chart.legend(legend, 0.5, 1.0);  // bottom centre: speeds are high but at the ends
    }
  }
  return canvas.take_image();
}

void write_flight_plot(const std::string& path, const WorldSpec& spec, const FlightTrace& trace,
                       int width, int height) {
  write_png(path, draw_flight_plot(spec, trace, width, height), kPlotPng);
}

}  // namespace cmasim::render
