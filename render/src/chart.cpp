// 2D charts on the software raster: layout, ticks, clipping and dashes.
#include "cmasim/render/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cmasim/render/bitmap_font.hpp"
#include "raster.hpp"

namespace cmasim::render {
namespace {

constexpr int kMaxTicks = 200;  // bounds the tick loops whatever the range

// Continuous clip rectangle in pixel coordinates.
struct Clip {
  double x0, y0, x1, y1;
};

// Liang-Barsky: clips the segment a + t (b - a), t in [0, 1], to `c`. False when nothing is left.
bool clip_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Clip& c, double& t0,
                  double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - c.x0, c.x1 - a.x(), a.y() - c.y0, c.y1 - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, r);
    } else {
      t1 = std::min(t1, r);
    }
    if (t0 > t1) return false;
  }
  return true;
}

// Sutherland-Hodgman against the four sides of `c`.
std::vector<Eigen::Vector2d> clip_polygon(std::vector<Eigen::Vector2d> poly, const Clip& c) {
  const auto side = [&](int k, const Eigen::Vector2d& p) {
    switch (k) {
      case 0:
        return p.x() - c.x0;
      case 1:
        return c.x1 - p.x();
      case 2:
        return p.y() - c.y0;
      default:
        return c.y1 - p.y();
    }
  };
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k < 4 && !poly.empty(); ++k) {
    out.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& a = poly[i];
      const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
      const double da = side(k, a), db = side(k, b);
      if (da >= 0.0) out.push_back(a);
      if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + da / (da - db) * (b - a));
    }
    poly.swap(out);
  }
  return poly;
}

// A segment in pixels, clipped, dashed from `phase` (pixels along the line so far).
void draw_segment(RgbaImage& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                  const LineStyle& s, const Clip& clip, double& phase) {
  if (!a.allFinite() || !b.allFinite()) return;
  const double length = (b - a).norm();
  double t0 = 0.0, t1 = 1.0;
  if (s.thickness_px > 0 && clip_segment(a, b, clip, t0, t1)) {
    const auto at = [&](double dist) { return a + (b - a) * (dist / std::max(length, 1e-12)); };
    const auto draw = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
      raster::line(img, p.x(), p.y(), q.x(), q.y(), s.color, s.thickness_px);
    };
    if (s.dash_px <= 0.0) {
      draw(a + t0 * (b - a), a + t1 * (b - a));
    } else {
      const double dash = std::max(1.0, s.dash_px), period = 2.0 * dash, end = t1 * length;
      for (double d = t0 * length; d < end;) {
        const double in_period = std::fmod(phase + d, period);
        if (in_period < dash) {
          const double e = std::min(end, d + dash - in_period);
          draw(at(d), at(e));
          d = e + 1e-9;
        } else {
          d += period - in_period;
        }
      }
    }
  }
  phase += length;
}

void draw_marker(RgbaImage& img, const Eigen::Vector2d& c, const LineStyle& s) {
  if (!c.allFinite()) return;
  const double r = s.marker_radius_px;
  const auto disc = [&](double radius, const Rgba& color) {
    std::vector<Eigen::Vector2d> poly;
    for (int i = 0; i < 24; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 24;
      poly.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a));
    }
    raster::fill_polygon(img, poly, color);
  };
  const int x = static_cast<int>(std::floor(c.x())), y = static_cast<int>(std::floor(c.y()));
  const int ri = s.marker_radius_px;
  switch (s.marker) {
    case Marker::None:
      break;
    case Marker::Disc:
      disc(r + 0.5, s.color);
      break;
    case Marker::Circle:
      disc(r + 0.5, s.color);
      disc(r - 1.0, {255, 255, 255, 255});  // hollow: a white centre
      break;
    case Marker::Square:
      raster::fill_rect(img, x - ri, y - ri, x + ri, y + ri, s.color);
      break;
    case Marker::Cross:
      raster::line(img, c.x() - r, c.y() - r, c.x() + r, c.y() + r, s.color, 2);
      raster::line(img, c.x() - r, c.y() + r, c.x() + r, c.y() - r, s.color, 2);
      break;
  }
}

// Ticks k * step inside [lo, hi].
template <typename F>
void for_each_tick(double lo, double hi, double step, F&& f) {
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  if (!std::isfinite(k0) || !std::isfinite(k1) || k1 - k0 > kMaxTicks) return;
  for (double k = k0; k <= k1; k += 1.0) f(k * step);
}

struct Steps {
  double x, y;
};

// A valid data range: finite, lo < hi.
void sanitize(double& lo, double& hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) lo -= 0.5, hi += 0.5;
}

ChartSpec sanitized(ChartSpec s) {
  sanitize(s.x_lo, s.x_hi);
  sanitize(s.y_lo, s.y_hi);
  s.text_scale = std::clamp(s.text_scale, 1, 8);
  s.title_scale = std::clamp(s.title_scale, 1, 8);
  return s;
}

Steps steps(const ChartSpec& s) {
  const double xs = s.x_hi - s.x_lo, ys = s.y_hi - s.y_lo;
  Steps st{tick_step(xs, 8), tick_step(ys, 6)};
  if (s.equal_aspect) st.x = st.y = tick_step(std::max(xs, ys), 8);  // same spacing both ways
  if (s.integer_x) st.x = std::max(1.0, st.x);
  return st;
}

int tick_length(const ChartSpec& s) {
  return 4 * s.text_scale;
}

}  // namespace

double tick_step(double span, int max_intervals) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, max_intervals);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw * (1.0 - 1e-9)) return m * p;
  }
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < 0.5 * step) v = 0.0;  // never "-0"
  char buf[32];
  if (step >= 1.0) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    const int digits = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 1, 6);
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  }
  return std::string(buf);
}

void round_out_to_ticks(double& lo, double& hi, int max_intervals) {
  sanitize(lo, hi);
  const double step = tick_step(hi - lo, max_intervals);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

ChartMargins chart_margins(const ChartSpec& spec) {
  const ChartSpec s = sanitized(spec);
  const int th = kGlyphHeight * s.text_scale;
  const Steps st = steps(s);
  int label_w = 0;
  for_each_tick(s.y_lo, s.y_hi, st.y, [&](double v) {
    label_w = std::max(label_w, text_width(tick_label(v, st.y), s.text_scale));
  });
  int last_x_w = 0;
  for_each_tick(s.x_lo, s.x_hi, st.x,
                [&](double v) { last_x_w = text_width(tick_label(v, st.x), s.text_scale); });
  ChartMargins m;
  m.top = (s.title.empty() ? 6 : 8 + kGlyphHeight * s.title_scale + 8) + th + 6;
  m.left = 8 + label_w + tick_length(s) + 4;
  m.bottom = tick_length(s) + 4 + th + 8 + th + 6;
  m.right = std::max(12 * s.text_scale, last_x_w / 2 + 4);
  return m;
}

PixelBox legend_size(const std::vector<LegendEntry>& entries, int text_scale) {
  const int s = std::clamp(text_scale, 1, 8);
  int w = 0;
  for (const LegendEntry& e : entries) w = std::max(w, text_width(e.text, s));
  return {0, 0, 4 + 22 * s + 6 + w + 6, 4 + static_cast<int>(entries.size()) * 12 * s + 2};
}

void draw_legend(RgbaImage& img, int x, int y, const std::vector<LegendEntry>& entries,
                 int text_scale, const Rgba& ink) {
  if (entries.empty()) return;
  const int s = std::clamp(text_scale, 1, 8);
  const PixelBox size = legend_size(entries, s);
  raster::fill_rect(img, x, y, x + size.width - 1, y + size.height - 1, {255, 255, 255, 255});
  raster::polygon_outline(img,
                          {{x, y},
                           {x + size.width - 1, y},
                           {x + size.width - 1, y + size.height - 1},
                           {x, y + size.height - 1}},
                          {150, 150, 150, 255});
  const Clip all{-1e9, -1e9, 1e9, 1e9};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const int row_y = y + 4 + static_cast<int>(i) * 12 * s;
    const double mid = row_y + 6.0 * s - 1.0;
    double phase = 0.0;
    draw_segment(img, {x + 4.0, mid}, {x + 4.0 + 22 * s, mid}, e.style, all, phase);
    draw_marker(img, {x + 4.0 + 11 * s, mid}, e.style);
    draw_text(img, x + 4 + 22 * s + 6, row_y + (12 * s - kGlyphHeight * s) / 2 - 1, e.text, ink, s);
  }
}

Chart::Chart(RgbaImage& image, const PixelBox& box, const ChartSpec& spec)
    : img_(image), spec_(sanitized(spec)) {
  const ChartSpec& s = spec_;
  const ChartMargins m = chart_margins(s);
  const double avail_w = std::max(1, box.width - m.left - m.right - 1);
  const double avail_h = std::max(1, box.height - m.top - m.bottom - 1);
  const double xs = s.x_hi - s.x_lo, ys = s.y_hi - s.y_lo;
  ppx_ = avail_w / xs;
  ppy_ = avail_h / ys;
  if (s.equal_aspect) ppx_ = ppy_ = std::min(ppx_, ppy_);
  const int pw = std::max(1, static_cast<int>(std::lround(xs * ppx_)));
  const int ph = std::max(1, static_cast<int>(std::lround(ys * ppy_)));
  plot_ = {box.x + m.left, box.y + m.top, pw + 1, ph + 1};
  const int x0 = plot_.x, y0 = plot_.y, x1 = x0 + pw, y1 = y0 + ph;
  const int th = kGlyphHeight * s.text_scale, tl = tick_length(s);
  raster::fill_rect(img_, x0, y0, x1, y1, s.background);

  const Steps st = steps(s);
  for_each_tick(s.x_lo, s.x_hi, st.x, [&](double v) {
    const int x = static_cast<int>(std::floor(to_px({v, s.y_lo}).x()));
    raster::fill_rect(img_, x, y0, x, y1, s.grid);
    raster::fill_rect(img_, x, y1 + 1, x, y1 + tl, s.ink);
    const std::string label = tick_label(v, st.x);
    draw_text(img_, x - text_width(label, s.text_scale) / 2, y1 + tl + 4, label, s.ink,
              s.text_scale);
  });
  for_each_tick(s.y_lo, s.y_hi, st.y, [&](double v) {
    const int y = static_cast<int>(std::floor(to_px({s.x_lo, v}).y()));
    raster::fill_rect(img_, x0, y, x1, y, s.grid);
    raster::fill_rect(img_, x0 - tl, y, x0 - 1, y, s.ink);
    const std::string label = tick_label(v, st.y);
    draw_text(img_, x0 - tl - 4 - text_width(label, s.text_scale), y - th / 2, label, s.ink,
              s.text_scale);
  });
  frame();
  draw_text(img_, x0 + (pw - text_width(s.x_label, s.text_scale)) / 2, y1 + tl + 4 + th + 8,
            s.x_label, s.ink, s.text_scale);
  draw_text(img_, box.x + 6, y0 - 6 - th, s.y_label, s.ink, s.text_scale);
  if (!s.title.empty()) {
    draw_text(img_, x0 + (pw - text_width(s.title, s.title_scale)) / 2, box.y + 8, s.title, s.ink,
              s.title_scale);
  }
}

Eigen::Vector2d Chart::to_px(const Eigen::Vector2d& p) const {
  return {plot_.x + (p.x() - spec_.x_lo) * ppx_,
          plot_.y + plot_.height - 1 - (p.y() - spec_.y_lo) * ppy_};
}

void Chart::frame() {
  const int x0 = plot_.x, y0 = plot_.y, x1 = x0 + plot_.width - 1, y1 = y0 + plot_.height - 1;
  raster::fill_rect(img_, x0, y0, x1, y0, spec_.ink);
  raster::fill_rect(img_, x0, y1, x1, y1, spec_.ink);
  raster::fill_rect(img_, x0, y0, x0, y1, spec_.ink);
  raster::fill_rect(img_, x1, y0, x1, y1, spec_.ink);
}

void Chart::segment(Eigen::Vector2d a, Eigen::Vector2d b, const LineStyle& style, double& phase) {
  // Inside the frame, with room for the square brush (raster::line floors its coordinates).
  const int lo = -(style.thickness_px - 1) / 2, hi = style.thickness_px / 2;
  const Clip clip{plot_.x + 1.0 - lo, plot_.y + 1.0 - lo, plot_.x + plot_.width - 1.0 - hi - 1e-6,
                  plot_.y + plot_.height - 1.0 - hi - 1e-6};
  draw_segment(img_, a, b, style, clip, phase);
}

void Chart::polyline(const std::vector<Eigen::Vector2d>& pts, const LineStyle& style, bool closed) {
  double phase = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    segment(to_px(pts[i - 1]), to_px(pts[i]), style, phase);
  if (closed && pts.size() > 2) segment(to_px(pts.back()), to_px(pts.front()), style, phase);
  if (style.marker != Marker::None)
    for (const Eigen::Vector2d& p : pts) marker(p, style);
}

void Chart::polygon(const std::vector<Eigen::Vector2d>& pts, const Rgba& fill) {
  std::vector<Eigen::Vector2d> px;
  px.reserve(pts.size());
  for (const Eigen::Vector2d& p : pts) {
    if (!p.allFinite()) return;
    px.push_back(to_px(p));
  }
  // Pixel centres strictly inside the frame.
  const Clip inner{plot_.x + 1.0, plot_.y + 1.0, plot_.x + plot_.width - 1.0,
                   plot_.y + plot_.height - 1.0};
  raster::fill_polygon(img_, clip_polygon(std::move(px), inner), fill);
}

void Chart::marker(const Eigen::Vector2d& p, const LineStyle& style) {
  const Eigen::Vector2d c = to_px(p);
  if (!(c.x() >= plot_.x && c.x() < plot_.x + plot_.width && c.y() >= plot_.y &&
        c.y() < plot_.y + plot_.height))
    return;
  draw_marker(img_, c, style);
}

void Chart::error_bar(double x, double lo, double hi, const Rgba& color, int whisker_px) {
  const LineStyle s{color, 1};
  const Eigen::Vector2d a = to_px({x, lo}), b = to_px({x, hi});
  double phase = 0.0;
  segment(a, b, s, phase);
  for (const Eigen::Vector2d& e : {a, b})
    segment(e - Eigen::Vector2d(whisker_px, 0), e + Eigen::Vector2d(whisker_px, 0), s, phase);
}

void Chart::legend(const std::vector<LegendEntry>& entries) {
  draw_legend(img_, plot_.x + 6, plot_.y + 6, entries, spec_.text_scale, spec_.ink);
}

}  // namespace cmasim::render
