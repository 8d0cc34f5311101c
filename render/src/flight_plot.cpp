// flight.png: speed, |a| and obstacle clearance over time, drawn with the 2D chart code.
#include "cmasim/render/flight_plot.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/renderer.hpp"
#include "contact_marks.hpp"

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

// Drone d's clearance at time t, linearly between its samples (the nearest sample's value where
// a neighbour is not finite); NaN when it has none.
double clearance_at(const std::vector<FlightPoint>& s, double t) {
  if (s.empty()) return NAN;
  const auto it = std::lower_bound(s.begin(), s.end(), t,
                                   [](const FlightPoint& p, double x) { return p.t < x; });
  if (it == s.begin()) return s.front().clearance;
  if (it == s.end()) return s.back().clearance;
  const FlightPoint &a = *(it - 1), &b = *it;
  if (!std::isfinite(a.clearance) || !std::isfinite(b.clearance))
    return t - a.t < b.t - t ? a.clearance : b.clearance;
  const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return a.clearance + f * (b.clearance - a.clearance);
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
  const auto drone = [&](int d) -> const std::vector<FlightPoint>& {
    return trace.drones[static_cast<std::size_t>(d)];
  };

  // Every axis follows the data: clearance may be negative (overlap) and as large as it is.
  double t_end = 1.0, vmax = 0.0, c_lo = INFINITY, c_hi = -INFINITY;
  for (int d = 0; d < nd; ++d) {
    if (!drone(d).empty()) t_end = std::max(t_end, double(drone(d).back().t));
    for (const FlightPoint& p : drone(d))
      if (std::isfinite(p.clearance)) {
        c_lo = std::min(c_lo, double(p.clearance));
        c_hi = std::max(c_hi, double(p.clearance));
      }
  }
  const bool have_clearance = std::isfinite(c_lo);
  if (!have_clearance) c_lo = 0.0, c_hi = 1.0;
  c_lo = std::min(c_lo, 0.0);  // contact (0) is always on the axis
  c_hi = std::max(c_hi, c_lo + 0.1);
  {
    // A margin below and above, so that a line at 0 or at the extremes is not hidden by the frame.
    const double pad = 0.06 * (c_hi - c_lo);
    c_lo -= pad;
    c_hi += pad;
  }
  for (const CommunitySpec& c : spec.communities) vmax = std::max(vmax, c.planner.vmax);
  double v_hi = std::max(vmax, 0.1);
  for (int d = 0; d < nd; ++d)
    for (const FlightPoint& p : drone(d)) v_hi = std::max(v_hi, double(p.speed));

  std::int64_t contacts_total = 0;
  for (std::int64_t n : trace.contact_count) contacts_total += n;

  struct Panel {
    Field field;
    const char* label;
    double lo, hi;
  };
  const Panel panels[3] = {
      {Field::Speed, "speed [m/s]", 0.0, 1.1 * v_hi},
      {Field::Accel, "|a| [m/s\u00b2]", 0.0, accel_top(trace)},
      {Field::Clearance, "obstacle clearance [m] (< 0: overlap)", c_lo, c_hi},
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
      for (const FlightPoint& p : drone(d)) {
        const float v = value(p, pn.field);
        if (!std::isfinite(v)) {
          flush();
          continue;
        }
        line.emplace_back(p.t, v);
      }
      flush();
    }
    if (pn.field == Field::Speed) {
      // Each community's own limit, dashed in its colour (the same value drawn once).
      for (std::size_t c = 0; c < spec.communities.size(); ++c) {
        const double v = spec.communities[c].planner.vmax;
        if (v > 0.0)
          chart.polyline({{0.0, v}, {t_end, v}},
                         {to_color(community_color(static_cast<int>(c))), 1.5 * lw, dash});
      }
    }
    if (pn.field == Field::Clearance) {
      chart.polyline({{0.0, 0.0}, {t_end, 0.0}}, {grey, lw, dash});
      if (!have_clearance)
        canvas.text(chart.plot_box().x + 0.5 * chart.plot_box().width,
                    chart.plot_box().y + 0.5 * chart.plot_box().height,
                    nd == 0 ? "no drones in this world" : "no obstacles in this world",
                    {text, kInk, false, HAlign::Center, VAlign::Middle});
      // A tick across the drone's line at each contact it started: drawn after every line, so
      // that no contact is hidden by another drone's line, and the kinds in reverse order of
      // kDroneContactKinds, so that drone-obstacle contacts (what this chart is about) are on top
      // of the drone-drone ones a packed flock starts by the thousand (thinner, shorter).
      for (int pass = 2; pass >= 0; --pass) {
        const ContactKind kind = kDroneContactKinds[pass];
        const bool main = kind == ContactKind::DroneObstacle;
        const double half = (main ? 0.7 : 0.45) * text / std::max(chart.pixels_per_y(), 1e-12);
        const LineStyle tick{contact_color(kind), main ? 2.0 * lw : lw};
        for (int d = 0; d < nd && d < static_cast<int>(trace.contacts.size()); ++d)
          for (const FlightContact& c : trace.contacts[static_cast<std::size_t>(d)]) {
            if (c.kind != kind) continue;
            double y = clearance_at(drone(d), c.t);
            if (!std::isfinite(y)) y = 0.0;
            y = std::clamp(y, pn.lo + half, pn.hi - half);
            chart.polyline({{c.t, y - half}, {c.t, y + half}}, tick);
          }
      }
      // The kinds that happened, with their counts, in the label's row at the right.
      std::vector<LegendEntry> marks;
      for (ContactKind kind : kDroneContactKinds) {
        const std::int64_t n = trace.contact_count[static_cast<std::size_t>(kind)];
        if (n > 0) marks.push_back({contact_label(kind, n), {contact_color(kind), 2.0 * lw}});
      }
      if (contacts_total == 0) marks.push_back({"no contacts", {grey, 0.0}});
      const PixelBox& pb = chart.plot_box();
      draw_legend_row(canvas, pb.x + pb.width - legend_row_width(marks, text),
                      pb.y - 0.6 * text - 0.5 * line_height(text), marks, text);
    }
    chart.frame();
    if (k == 0) {
      std::vector<LegendEntry> legend;
      for (std::size_t c = 0; c < spec.communities.size() && c < 12; ++c)
        legend.push_back(
            {spec.communities[c].name, {to_color(community_color(static_cast<int>(c))), 2.0 * lw}});
      legend.push_back({"vmax", {grey, 1.5 * lw, dash}});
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
