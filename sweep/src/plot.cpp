// sweep.png: box plots of each metric against each swept parameter, drawn with render/'s 2D
// chart code (one panel per metric and parameter; the other parameters pooled).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
#include "records.hpp"

namespace cmasim::sweep {
namespace {

using render::Rgba;
constexpr int kPanelW = 420, kPanelH = 300;
constexpr Rgba kBox{70, 110, 190, 255};
constexpr Rgba kFill{205, 218, 242, 255};
constexpr Rgba kMedian{200, 40, 40, 255};
constexpr double kText = 12.0, kTitle = 14.0;  // font sizes [px]

double value_of(const Json& r, const std::string& m) {
  if (record_status(r) != "ok") return NAN;
  const Json& d = r["derived"];
  const Json* at = nullptr;
  if (d.is_object() && d.contains(m)) {
    at = &d[m];
  } else {
    at = &r["summary"];
    std::size_t start = 0;
    for (;;) {
      const std::size_t dot = m.find('.', start);
      const std::string seg =
          m.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (at->is_object() && at->contains(seg))
        at = &(*at)[seg];
      else if (at->is_array() && !seg.empty() &&
               seg.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(seg) < at->size())
        at = &(*at)[std::stoul(seg)];
      else
        return NAN;
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }
  if (at->is_number()) return at->get<double>();
  if (at->is_boolean()) return at->get<bool>() ? 1.0 : 0.0;
  return NAN;
}

// Linear-interpolated quantile of sorted data.
double quantile(const std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// One panel: the metric's distribution for each value of one dimension.
void panel(render::Canvas& canvas, const render::PixelBox& box, const std::string& metric,
           const std::string& dim, const std::vector<std::string>& categories,
           const std::vector<std::vector<double>>& data) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& d : data)
    for (double v : d) lo = std::min(lo, v), hi = std::max(hi, v);
  const bool empty = !std::isfinite(lo);
  if (empty) lo = 0, hi = 1;
  if (hi - lo < 1e-9 * std::max(1.0, std::fabs(lo))) lo -= 0.5, hi += 0.5;  // one value
  const double pad = 0.05 * (hi - lo);
  lo -= pad, hi += 3.0 * pad;  // room above the highest box for its "n = " label
  render::round_out_to_ticks(lo, hi, 6);
  render::ChartSpec s;
  const std::string unit = metric_unit(metric);
  s.title = metric;
  s.y_label = metric + (unit.empty() ? "" : " [" + unit + "]");
  s.x_label = dim + "   (n: runs in the box)";
  s.x_lo = 0.5;
  s.x_hi = static_cast<double>(categories.size()) + 0.5;
  s.y_lo = lo;
  s.y_hi = hi;
  s.x_categories = categories;
  s.text_px = kText;
  s.title_px = kTitle;
  render::Chart chart(canvas, box, s);
  const render::PixelBox& pb = chart.plot_box();
  for (std::size_t i = 0; i < data.size(); ++i) {
    std::vector<double> v = data[i];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const double q1 = quantile(v, 0.25), med = quantile(v, 0.5), q3 = quantile(v, 0.75);
    const double iqr = q3 - q1;
    double wlo = q1, whi = q3;
    for (double x : v) {
      if (x >= q1 - 1.5 * iqr) wlo = std::min(wlo, x);
      if (x <= q3 + 1.5 * iqr) whi = std::max(whi, x);
    }
    const double x = static_cast<double>(i + 1), w = 0.3;
    chart.polygon({{x - w, q1}, {x + w, q1}, {x + w, q3}, {x - w, q3}}, kFill);
    render::LineStyle line{kBox, 1.2};
    chart.polyline({{x - w, q1}, {x + w, q1}, {x + w, q3}, {x - w, q3}}, line, true);
    chart.polyline({{x, q3}, {x, whi}}, line);
    chart.polyline({{x, q1}, {x, wlo}}, line);
    chart.polyline({{x - w / 2, whi}, {x + w / 2, whi}}, line);
    chart.polyline({{x - w / 2, wlo}, {x + w / 2, wlo}}, line);
    chart.polyline({{x - w, med}, {x + w, med}}, render::LineStyle{kMedian, 2});
    render::LineStyle dot{kBox, 1};
    dot.marker = render::Marker::Circle;
    dot.marker_radius_px = 2.5;
    for (double o : v)
      if (o < wlo || o > whi) chart.marker({x, o}, dot);
    // n above the box's top (its highest point), inside the plot: how many runs it summarises.
    const double top_px = chart.to_px({x, v.back()}).y() - 0.4 * kText;
    canvas.text(chart.to_px({x, v.back()}).x(),
                std::max(top_px, pb.y + 0.3 * kText + 0.5 * render::line_height(kText)),
                "n = " + std::to_string(v.size()),
                {kText, render::kInk, false, render::HAlign::Center, render::VAlign::Baseline});
  }
  if (empty) {
    canvas.text(pb.x + 0.5 * pb.width, pb.y + 0.5 * pb.height, "no finished run has this figure",
                {kText, render::kInk, false, render::HAlign::Center, render::VAlign::Middle});
  }
  chart.frame();
}

}  // namespace

void write_box_plots(const std::string& path, const TableInfo& info,
                     const std::vector<Json>& records) {
  // Dimensions: each parameter that takes more than one value, and the world if several.
  struct Dim {
    std::string name;
    std::vector<std::string> categories;  // in order of first appearance (the spec's order)
    std::vector<int> of_record;
  };
  std::vector<Dim> dims;
  const auto add_dim = [&](const std::string& name, const auto& get) {
    Dim d{name, {}, {}};
    std::map<std::string, int> idx;
    for (const Json& r : records) {
      const std::string v = get(r);
      auto it = idx.find(v);
      if (it == idx.end()) {
        it = idx.emplace(v, static_cast<int>(d.categories.size())).first;
        d.categories.push_back(v.empty() ? "(world's)" : v);
      }
      d.of_record.push_back(it->second);
    }
    if (d.categories.size() > 1) dims.push_back(std::move(d));
  };
  add_dim("world", [](const Json& r) { return r["world"].get<std::string>(); });
  for (std::size_t p = 0; p < info.parameters.size(); ++p)
    add_dim(info.parameters[p], [p](const Json& r) { return r["values"][p].get<std::string>(); });
  if (dims.empty()) {
    Dim all{"all runs", {"all"}, std::vector<int>(records.size(), 0)};
    dims.push_back(all);
  }
  const int cols = static_cast<int>(dims.size()), rows = static_cast<int>(info.metrics.size());
  render::Canvas canvas(cols * kPanelW, std::max(1, rows) * kPanelH);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Dim& d = dims[c];
      std::vector<std::vector<double>> data(d.categories.size());
      for (std::size_t i = 0; i < records.size(); ++i) {
        const double v = value_of(records[i], info.metrics[r]);
        if (std::isfinite(v)) data[d.of_record[i]].push_back(v);
      }
      panel(canvas, {c * kPanelW, r * kPanelH, kPanelW, kPanelH}, info.metrics[r], d.name,
            d.categories, data);
    }
  }
  render::write_png(path, canvas.image(), render::kPlotPng);
}

}  // namespace cmasim::sweep
