// 2D charts drawn with Cairo: layout, ticks, clipping and dashes.
#include "cmasim/render/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cairo_canvas.hpp"

namespace cmasim::render {
namespace {

constexpr int kMaxTicks = 200;  // bounds the tick loops whatever the range

// Data is clipped exactly by Cairo; these bound what reaches it first (Cairo's fixed-point
// coordinates overflow beyond ~8 million pixels): a margin far outside any canvas.
constexpr double kFar = 1e5;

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

double font_size(double px) {
  return std::isfinite(px) ? std::clamp(px, 4.0, 200.0) : 12.0;
}

ChartSpec sanitized(ChartSpec s) {
  sanitize(s.x_lo, s.x_hi);
  sanitize(s.y_lo, s.y_hi);
  s.text_px = font_size(s.text_px);
  s.title_px = font_size(s.title_px);
  return s;
}

Steps steps(const ChartSpec& s) {
  const double xs = s.x_hi - s.x_lo, ys = s.y_hi - s.y_lo;
  Steps st{tick_step(xs, 8), tick_step(ys, 6)};
  if (s.equal_aspect) st.x = st.y = tick_step(std::max(xs, ys), 8);  // same spacing both ways
  if (s.integer_x) st.x = std::max(1.0, st.x);
  return st;
}

double tick_length(const ChartSpec& s) {
  return std::round(0.4 * s.text_px);
}

// The x ticks: (x, label) for each, numbers or the categories.
template <typename F>
void for_each_x_tick(const ChartSpec& s, double step, F&& f) {
  if (s.x_categories.empty()) {
    for_each_tick(s.x_lo, s.x_hi, step, [&](double v) { f(v, tick_label(v, step)); });
    return;
  }
  for (std::size_t i = 0; i < s.x_categories.size() && i < static_cast<std::size_t>(kMaxTicks);
       ++i) {
    const double v = static_cast<double>(i + 1);
    if (v >= s.x_lo && v <= s.x_hi) f(v, s.x_categories[i]);
  }
}

void set_line(cairo_t* cr, double width, double dash) {
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  // Round caps join short segments smoothly; dashes keep square ends so their gaps stay open.
  cairo_set_line_cap(cr, dash > 0.0 ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
}

void draw_marker(CairoCanvas& cc, const Eigen::Vector2d& c, const LineStyle& s) {
  if (!c.allFinite() || s.marker == Marker::None) return;
  cairo_t* cr = cc.cr();
  const double r = std::clamp(s.marker_radius_px, 0.5, 100.0);
  cairo_new_path(cr);
  cc.color(s.color);
  switch (s.marker) {
    case Marker::None:
      break;
    case Marker::Disc:
      cairo_arc(cr, c.x(), c.y(), r + 0.5, 0.0, 2.0 * std::numbers::pi);
      cairo_fill(cr);
      break;
    case Marker::Circle:  // hollow: a white centre inside a ring
      cairo_arc(cr, c.x(), c.y(), r, 0.0, 2.0 * std::numbers::pi);
      cc.color(kWhite);
      cairo_fill_preserve(cr);
      cc.color(s.color);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
      break;
    case Marker::Square:  // 2r + 1 pixels a side, on whole pixels when c is a pixel centre
      cairo_rectangle(cr, c.x() - r - 0.5, c.y() - r - 0.5, 2.0 * r + 1.0, 2.0 * r + 1.0);
      cairo_fill(cr);
      break;
    case Marker::Cross:
      cairo_move_to(cr, c.x() - r, c.y() - r);
      cairo_line_to(cr, c.x() + r, c.y() + r);
      cairo_move_to(cr, c.x() - r, c.y() + r);
      cairo_line_to(cr, c.x() + r, c.y() - r);
      cairo_set_line_width(cr, 2.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
      break;
  }
}

// A polyline in canvas coordinates: segments with a non-finite end are left out, the dash phase
// runs on along the whole line (across gaps too), as one path per unbroken run.
void draw_polyline(CairoCanvas& cc, const std::vector<Eigen::Vector2d>& px, bool closed,
                   const LineStyle& s, const Clip& bound) {
  if (!(s.thickness_px > 0.0) || px.size() < 2) return;
  cairo_t* cr = cc.cr();
  const double dash = s.dash_px > 0.0 ? std::max(1.0, s.dash_px) : 0.0;
  set_line(cr, std::min(s.thickness_px, 100.0), dash);
  cc.color(s.color);
  if (s.fast_antialias) cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);
  cairo_new_path(cr);
  bool open = false;
  const auto stroke = [&] {
    if (open) cairo_stroke(cr);
    open = false;
  };
  double phase = 0.0;
  const auto segment = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if (!a.allFinite() || !b.allFinite()) return stroke();
    const double length = (b - a).norm();
    double t0 = 0.0, t1 = 1.0;
    if (clip_segment(a, b, bound, t0, t1)) {
      if (!open || t0 > 0.0) {
        stroke();
        if (dash > 0.0) {
          const double pattern[2] = {dash, dash};
          cairo_set_dash(cr, pattern, 2, std::fmod(phase + t0 * length, 2.0 * dash));
        }
        const Eigen::Vector2d p = a + t0 * (b - a);
        cairo_move_to(cr, p.x(), p.y());
        open = true;
      }
      const Eigen::Vector2d q = a + t1 * (b - a);
      cairo_line_to(cr, q.x(), q.y());
      if (t1 < 1.0) stroke();
    } else {
      stroke();
    }
    phase += length;
  };
  for (std::size_t i = 1; i < px.size(); ++i) segment(px[i - 1], px[i]);
  if (closed && px.size() > 2) segment(px.back(), px.front());
  stroke();
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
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
  const double t = s.text_px, th = line_height(t), tl = tick_length(s);
  const Steps st = steps(s);
  double label_w = 0.0;
  for_each_tick(s.y_lo, s.y_hi, st.y,
                [&](double v) { label_w = std::max(label_w, text_width(tick_label(v, st.y), t)); });
  double last_x_w = 0.0;
  if (s.x_categories.empty())
    for_each_x_tick(s, st.x, [&](double, const std::string& l) { last_x_w = text_width(l, t); });
  const double title = s.title.empty() ? 0.0 : 0.4 * t + line_height(s.title_px);
  const double y_label = s.y_label.empty() ? 0.0 : th + 0.6 * t;
  const double x_label = s.x_label.empty() ? 0.0 : 0.3 * t + th;
  ChartMargins m;
  m.top = static_cast<int>(std::ceil(title + y_label + 0.6 * t));
  m.left = std::max(s.min_left_px, static_cast<int>(std::ceil(0.5 * t + label_w + 0.3 * t + tl)));
  m.bottom = static_cast<int>(std::ceil(tl + 0.2 * t + th + x_label + 0.4 * t));
  m.right = static_cast<int>(std::ceil(std::max(t, last_x_w / 2 + 0.3 * t)));
  return m;
}

namespace {
constexpr double kSample = 2.2, kGap = 0.5, kRowSpacing = 1.2;  // in em

// One legend entry from x: the line sample with its marker, then the text, centred on y.
void draw_entry(Canvas& canvas, double x, double y, const LegendEntry& e, double t,
                const Rgba& ink) {
  CairoCanvas& cc = canvas.cairo();
  draw_polyline(cc, {{x, y}, {x + kSample * t, y}}, false, e.style, {-kFar, -kFar, kFar, kFar});
  draw_marker(cc, {x + 0.5 * kSample * t, y}, e.style);
  canvas.text(x + (kSample + kGap) * t, y, e.text, {t, ink, false, HAlign::Left, VAlign::Middle});
}

struct LegendLayout {
  double pad, row, sample, gap, text_w, value_w, width, height;
};
LegendLayout legend_layout(const std::vector<LegendEntry>& entries, double t) {
  LegendLayout l{0.5 * t, 1.45 * t, kSample * t, kGap * t, 0.0, 0.0, 0.0, 0.0};
  for (const LegendEntry& e : entries) {
    l.text_w = std::max(l.text_w, text_width(e.text, t));
    if (!e.value.empty()) l.value_w = std::max(l.value_w, text_width(e.value, t));
  }
  l.width = l.pad + l.sample + l.gap + l.text_w + (l.value_w > 0.0 ? t + l.value_w : 0.0) + l.pad;
  l.height = 2.0 * (0.2 * t) + static_cast<double>(entries.size()) * l.row;
  return l;
}
}  // namespace

PixelBox legend_size(const std::vector<LegendEntry>& entries, double text_px) {
  const LegendLayout l = legend_layout(entries, font_size(text_px));
  return {0, 0, static_cast<int>(std::ceil(l.width)), static_cast<int>(std::ceil(l.height))};
}

void draw_legend(Canvas& canvas, int x, int y, const std::vector<LegendEntry>& entries,
                 double text_px, const Rgba& ink) {
  if (entries.empty()) return;
  const double t = font_size(text_px);
  const LegendLayout l = legend_layout(entries, t);
  const PixelBox size = legend_size(entries, t);
  CairoCanvas& cc = canvas.cairo();
  cairo_t* cr = cc.cr();
  canvas.fill_rect(x, y, size.width, size.height, kWhite);
  cairo_rectangle(cr, x + 0.5, y + 0.5, size.width - 1.0, size.height - 1.0);
  cc.color({150, 150, 150, 255});
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double mid = y + 0.2 * t + (static_cast<double>(i) + 0.5) * l.row;
    draw_entry(canvas, x + l.pad, mid, e, t, ink);
    if (!e.value.empty()) {
      canvas.text(x + l.width - l.pad, mid, e.value,
                  {t, ink, false, HAlign::Right, VAlign::Middle});
    }
  }
}

double legend_row_width(const std::vector<LegendEntry>& entries, double text_px) {
  const double t = font_size(text_px);
  double w = 0.0;
  for (const LegendEntry& e : entries)
    w += (w > 0.0 ? kRowSpacing * t : 0.0) + kSample * t + kGap * t + text_width(e.text, t);
  return w;
}

void draw_legend_row(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries,
                     double text_px, const Rgba& ink) {
  const double t = font_size(text_px);
  for (const LegendEntry& e : entries) {
    draw_entry(canvas, x, y, e, t, ink);
    x += kSample * t + kGap * t + text_width(e.text, t) + kRowSpacing * t;
  }
}

Chart::Chart(Canvas& canvas, const PixelBox& box, const ChartSpec& spec)
    : canvas_(canvas), spec_(sanitized(spec)) {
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
  const int x0 = plot_.x, y0 = plot_.y, y1 = y0 + ph;
  const double t = s.text_px, th = line_height(t), tl = tick_length(s);
  canvas_.fill_rect(x0, y0, pw + 1, ph + 1, s.background);

  CairoCanvas& cc = canvas_.cairo();
  cairo_t* cr = cc.cr();
  // Grid and ticks: 1 px lines through pixel centres, so they stay crisp.
  const auto crisp = [](double v) { return std::floor(v) + 0.5; };
  const Steps st = steps(s);
  cairo_set_line_width(cr, 1.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for_each_x_tick(s, st.x, [&](double v, const std::string&) {
    const double x = crisp(to_px({v, s.y_lo}).x());
    cairo_move_to(cr, x, y0 + 1.0);
    cairo_line_to(cr, x, y1);
  });
  for_each_tick(s.y_lo, s.y_hi, st.y, [&](double v) {
    const double y = crisp(to_px({s.x_lo, v}).y());
    cairo_move_to(cr, x0 + 1.0, y);
    cairo_line_to(cr, x0 + pw, y);
  });
  cc.color(s.grid);
  cairo_stroke(cr);
  for_each_x_tick(s, st.x, [&](double v, const std::string&) {
    const double x = crisp(to_px({v, s.y_lo}).x());
    cairo_move_to(cr, x, y1 + 1.0);
    cairo_line_to(cr, x, y1 + 1.0 + tl);
  });
  for_each_tick(s.y_lo, s.y_hi, st.y, [&](double v) {
    const double y = crisp(to_px({s.x_lo, v}).y());
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x0 - tl, y);
  });
  cc.color(s.ink);
  cairo_stroke(cr);

  TextStyle text{t, s.ink, false, HAlign::Center, VAlign::Top};
  const double slot = s.x_categories.empty() ? 1e9 : std::max(0.0, ppx_ - 0.4 * t);
  const double x_labels_y = y1 + 1.0 + tl + 0.2 * t;
  for_each_x_tick(s, st.x, [&](double v, const std::string& label) {
    canvas_.text(to_px({v, s.y_lo}).x(), x_labels_y, fit_text(label, slot, t), text);
  });
  text.h = HAlign::Right;
  text.v = VAlign::Middle;
  for_each_tick(s.y_lo, s.y_hi, st.y, [&](double v) {
    canvas_.text(x0 - tl - 0.3 * t, to_px({s.x_lo, v}).y(), tick_label(v, st.y), text);
  });
  frame();
  text.v = VAlign::Top;
  if (!s.x_label.empty()) {
    text.h = HAlign::Center;
    canvas_.text(x0 + 0.5 * pw, x_labels_y + th + 0.3 * t, s.x_label, text);
  }
  if (!s.y_label.empty()) {
    text.h = HAlign::Left;
    canvas_.text(box.x + 0.5 * t, y0 - 0.6 * t - th, s.y_label, text);
  }
  if (!s.title.empty()) {
    const TextStyle title{s.title_px, s.ink, true, HAlign::Center, VAlign::Top};
    canvas_.text(x0 + 0.5 * pw, box.y + 0.4 * t, s.title, title);
  }
}

Eigen::Vector2d Chart::to_px(const Eigen::Vector2d& p) const {
  return {plot_.x + 0.5 + (p.x() - spec_.x_lo) * ppx_,
          plot_.y + plot_.height - 0.5 - (p.y() - spec_.y_lo) * ppy_};
}

void Chart::frame() {
  cairo_t* cr = canvas_.cairo().cr();
  cairo_rectangle(cr, plot_.x + 0.5, plot_.y + 0.5, plot_.width - 1.0, plot_.height - 1.0);
  canvas_.cairo().color(spec_.ink);
  cairo_set_line_width(cr, 1.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_stroke(cr);
}

void Chart::clip_to_inside() {
  cairo_t* cr = canvas_.cairo().cr();
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, plot_.x + 1.0, plot_.y + 1.0, plot_.width - 2.0, plot_.height - 2.0);
  cairo_clip(cr);
}

void Chart::polyline(const std::vector<Eigen::Vector2d>& pts, const LineStyle& style, bool closed) {
  std::vector<Eigen::Vector2d> px;
  px.reserve(pts.size());
  for (const Eigen::Vector2d& p : pts) px.push_back(to_px(p));
  clip_to_inside();
  draw_polyline(canvas_.cairo(), px, closed, style,
                {plot_.x - kFar, plot_.y - kFar, plot_.x + kFar, plot_.y + kFar});
  cairo_restore(canvas_.cairo().cr());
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
  px =
      clip_polygon(std::move(px), {plot_.x - kFar, plot_.y - kFar, plot_.x + kFar, plot_.y + kFar});
  if (px.size() < 3) return;
  cairo_t* cr = canvas_.cairo().cr();
  clip_to_inside();
  cairo_move_to(cr, px[0].x(), px[0].y());
  for (std::size_t i = 1; i < px.size(); ++i) cairo_line_to(cr, px[i].x(), px[i].y());
  cairo_close_path(cr);
  canvas_.cairo().color(fill);
  cairo_fill(cr);
  cairo_restore(cr);
}

void Chart::marker(const Eigen::Vector2d& p, const LineStyle& style) {
  const Eigen::Vector2d c = to_px(p);
  if (!(c.x() >= plot_.x && c.x() < plot_.x + plot_.width && c.y() >= plot_.y &&
        c.y() < plot_.y + plot_.height))
    return;
  clip_to_inside();
  draw_marker(canvas_.cairo(), c, style);
  cairo_restore(canvas_.cairo().cr());
}

void Chart::error_bar(double x, double lo, double hi, const Rgba& color, double whisker_px) {
  const Eigen::Vector2d a = to_px({x, lo}), b = to_px({x, hi});
  if (!a.allFinite() || !b.allFinite()) return;
  const Eigen::Vector2d w(std::clamp(whisker_px, 0.0, 100.0), 0.0);
  const Clip bound{plot_.x - kFar, plot_.y - kFar, plot_.x + kFar, plot_.y + kFar};
  const LineStyle s{color, 1.0};
  clip_to_inside();
  using V = Eigen::Vector2d;
  for (const std::vector<V>& bar : {std::vector<V>{a, b}, {a - w, a + w}, {b - w, b + w}})
    draw_polyline(canvas_.cairo(), bar, false, s, bound);
  cairo_restore(canvas_.cairo().cr());
}

void Chart::legend(const std::vector<LegendEntry>& entries, double fx, double fy) {
  const double inset = std::round(0.5 * spec_.text_px);
  const PixelBox size = legend_size(entries, spec_.text_px);
  const double room_x = std::max(0.0, plot_.width - 2.0 * inset - size.width);
  const double room_y = std::max(0.0, plot_.height - 2.0 * inset - size.height);
  const auto at = [](double f, double room) {
    return std::lround((std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.0) * room);
  };
  draw_legend(canvas_, plot_.x + static_cast<int>(inset + at(fx, room_x)),
              plot_.y + static_cast<int>(inset + at(fy, room_y)), entries, spec_.text_px,
              spec_.ink);
}

}  // namespace cmasim::render
