#include "verify_plot.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cmasim/planner/verify/methods.hpp"

namespace cmasim::cli {
namespace {

// 5x7 glyphs, one byte per row, bit 4 = leftmost column. Lowercase maps to uppercase.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
    {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}},
    {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
    {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'\'', {0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}},
    {'!', {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
    {'^', {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00}},
    {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
};

const Glyph* glyph(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrey{120, 120, 120};
constexpr Rgb kLight{225, 225, 225};
constexpr Rgb kWhite{255, 255, 255};

// Tick step of about `target` ticks over `span`: 1, 2 or 5 times a power of ten.
double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string format_tick(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

}  // namespace

Canvas::Canvas(int width, int height, Rgb background)
    : width_(std::max(1, width)),
      height_(std::max(1, height)),
      pixels_(static_cast<std::size_t>(width_) * height_ * 3),
      clip_{0, 0, width_ - 1, height_ - 1} {
  for (std::size_t i = 0; i < pixels_.size(); i += 3) {
    pixels_[i] = background.r;
    pixels_[i + 1] = background.g;
    pixels_[i + 2] = background.b;
  }
}

Rgb Canvas::get(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  if (x < clip_[0] || y < clip_[1] || x > clip_[2] || y > clip_[3]) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  pixels_[i] = c.r;
  pixels_[i + 1] = c.g;
  pixels_[i + 2] = c.b;
}

void Canvas::blit(const Canvas& other, int x, int y) {
  for (int j = 0; j < other.height(); ++j)
    for (int i = 0; i < other.width(); ++i) set(x + i, y + j, other.get(i, j));
}

void Canvas::fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  for (int y = std::max(0, y0); y <= std::min(height_ - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(width_ - 1, x1); ++x) set(x, y, c);
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb c) {
  fill_rect(x0, y0, x1, y0, c);
  fill_rect(x0, y1, x1, y1, c);
  fill_rect(x0, y0, x0, y1, c);
  fill_rect(x1, y0, x1, y1, c);
}

void Canvas::disc(double cx, double cy, double radius, Rgb c) {
  const int x0 = static_cast<int>(std::floor(cx - radius)),
            x1 = static_cast<int>(std::ceil(cx + radius));
  const int y0 = static_cast<int>(std::floor(cy - radius)),
            y1 = static_cast<int>(std::ceil(cy + radius));
  const double r2 = radius * radius;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r2 + 0.25) set(x, y, c);
    }
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, double thickness,
                  double dash) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2.0)));
  const double r = 0.5 * std::max(1.0, thickness);
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (dash > 0.0 && std::fmod(t * length, 2.0 * dash) > dash) continue;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    if (thickness <= 1.0) {
      set(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)), c);
    } else {
      disc(x, y, r, c);
    }
  }
}

void Canvas::fill_polygon(const std::vector<std::pair<double, double>>& pts, Rgb c) {
  if (pts.size() < 3) return;
  double ymin = pts[0].second, ymax = ymin;
  for (const auto& p : pts) {
    ymin = std::min(ymin, p.second);
    ymax = std::max(ymax, p.second);
  }
  std::vector<double> xs;
  for (int y = std::max(0, static_cast<int>(std::floor(ymin)));
       y <= std::min(height_ - 1, static_cast<int>(std::ceil(ymax))); ++y) {
    const double yc = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto& a = pts[i];
      const auto& b = pts[(i + 1) % pts.size()];
      if ((a.second <= yc) != (b.second <= yc))
        xs.push_back(a.first + (yc - a.second) / (b.second - a.second) * (b.first - a.first));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
      for (int x = static_cast<int>(std::ceil(xs[k] - 0.5));
           x <= static_cast<int>(std::floor(xs[k + 1] - 0.5)); ++x)
        set(x, y, c);
  }
}

void Canvas::text(int x, int y, std::string_view s, Rgb c, int scale) {
  for (const char ch : s) {
    if (const Glyph* g = glyph(ch)) {
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (g->rows[row] & (0x10 >> col))
            fill_rect(x + col * scale, y + row * scale, x + (col + 1) * scale - 1,
                      y + (row + 1) * scale - 1, c);
    }
    x += 6 * scale;
  }
}

void Canvas::text_vertical(int x, int y, std::string_view s, Rgb c, int scale) {
  // Rotated 90 degrees counter-clockwise: glyph column -> image row (bottom-up).
  for (const char ch : s) {
    if (const Glyph* g = glyph(ch)) {
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (g->rows[row] & (0x10 >> col))
            fill_rect(x + row * scale, y - (col + 1) * scale + 1, x + (row + 1) * scale - 1,
                      y - col * scale, c);
    }
    y -= 6 * scale;
  }
}

bool write_png(const std::string& path, const Canvas& canvas, std::string& error) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    error = "cannot open " + tmp + " for writing";
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    std::remove(tmp.c_str());
    error = "libpng: out of memory";
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    std::remove(tmp.c_str());
    error = "libpng: cannot write " + tmp;
    return false;
  }
  png_init_io(png, f);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, canvas.width(), canvas.height(), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::uint8_t* data = canvas.rgb().data();
  for (int y = 0; y < canvas.height(); ++y)
    png_write_row(png, data + static_cast<std::size_t>(y) * canvas.width() * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) {
    std::remove(tmp.c_str());
    error = "cannot write " + tmp;
    return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    error = "cannot rename " + tmp + " to " + path + ": " + ec.message();
    return false;
  }
  return true;
}

void draw_chart(Canvas& cv, int bx, int by, int bw, int bh, std::string_view title,
                std::string_view x_label, std::string_view y_label,
                const std::vector<Series>& series, bool integer_x) {
  const int left = bx + 64, right = bx + bw - 12, top = by + 28, bottom = by + bh - 44;
  cv.text(bx + (bw - Canvas::text_width(title, 2)) / 2, by + 4, title, kBlack, 2);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const Series& s : series) {
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.lo.empty() ? s.y[i] : s.lo[i]);
      ymax = std::max(ymax, s.hi.empty() ? s.y[i] : s.hi[i]);
    }
  }
  if (!std::isfinite(xmin)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (xmax - xmin < 1e-12) xmin -= 0.5, xmax += 0.5;
  if (ymax - ymin < 1e-9) ymin -= 0.5, ymax += 0.5;
  const double xpad = integer_x ? 0.3 : 0.02 * (xmax - xmin);
  xmin -= xpad;
  xmax += xpad;
  const double ystep = nice_step(ymax - ymin, 6);
  ymin = std::floor(ymin / ystep) * ystep;
  ymax = std::ceil(ymax / ystep) * ystep;
  const auto px = [&](double x) { return left + (x - xmin) / (xmax - xmin) * (right - left); };
  const auto py = [&](double y) { return bottom - (y - ymin) / (ymax - ymin) * (bottom - top); };
  // Grid, ticks and labels.
  for (double v = ymin; v <= ymax + 0.5 * ystep; v += ystep) {
    const int y = static_cast<int>(std::lround(py(v)));
    cv.fill_rect(left, y, right, y, kLight);
    const std::string label = format_tick(v, ystep);
    cv.text(left - 6 - Canvas::text_width(label), y - 3, label, kBlack);
  }
  const double xstep =
      integer_x ? std::max(1.0, nice_step(xmax - xmin, 8)) : nice_step(xmax - xmin, 6);
  for (double v = std::ceil(xmin / xstep) * xstep; v <= xmax; v += xstep) {
    const int x = static_cast<int>(std::lround(px(v)));
    cv.fill_rect(x, bottom, x, bottom + 4, kBlack);
    const std::string label = format_tick(v, xstep);
    cv.text(x - Canvas::text_width(label) / 2, bottom + 8, label, kBlack);
  }
  cv.rect(left, top, right, bottom, kBlack);
  cv.text(left + (right - left - Canvas::text_width(x_label)) / 2, bottom + 24, x_label, kBlack);
  cv.text_vertical(bx + 4, top + (bottom - top + Canvas::text_width(y_label)) / 2, y_label, kBlack);
  // Series; error bars offset a little per series so they do not hide each other.
  const double spread = integer_x ? 0.04 : 0.0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const double off = spread * (static_cast<double>(k) - 0.5 * (series.size() - 1));
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double x = px(s.x[i] + off), y = py(s.y[i]);
      if (i > 0)
        cv.line(px(s.x[i - 1] + off), py(s.y[i - 1]), x, y, s.color, 2.0, s.dashed ? 5.0 : 0.0);
      if (!s.lo.empty()) {
        cv.line(x, py(s.lo[i]), x, py(s.hi[i]), s.color, 1.0);
        cv.line(x - 3, py(s.lo[i]), x + 3, py(s.lo[i]), s.color, 1.0);
        cv.line(x - 3, py(s.hi[i]), x + 3, py(s.hi[i]), s.color, 1.0);
      }
      cv.disc(x, y, 3.0, s.color);
    }
  }
  // Legend, top-left inside the plot.
  int ly = top + 6;
  int lw = 0;
  for (const Series& s : series) lw = std::max(lw, Canvas::text_width(s.name));
  cv.fill_rect(left + 4, top + 2, left + 34 + lw, top + 10 + 12 * static_cast<int>(series.size()),
               kWhite);
  for (const Series& s : series) {
    cv.line(left + 8, ly + 3, left + 24, ly + 3, s.color, 2.0, s.dashed ? 3.0 : 0.0);
    cv.text(left + 28, ly, s.name, kBlack);
    ly += 12;
  }
}

Rgb method_color(planner::verify::Method m) {
  using planner::verify::Method;
  switch (m) {
    case Method::Cma:
      return {214, 39, 40};
    case Method::CmaRaw:
      return {255, 152, 150};
    case Method::CmaPaper:
      return {31, 119, 180};
    case Method::CmaPaperRaw:
      return {158, 200, 232};
    case Method::AStar:
      return {44, 160, 44};
    case Method::ThetaStar:
      return {148, 103, 189};
    case Method::Optimum:
      return {0, 0, 0};
  }
  return kGrey;
}

Canvas verify_figure(const std::vector<planner::verify::Summary>& summaries,
                     std::string_view title) {
  using planner::verify::kAllMethods;
  using planner::verify::Method;
  Canvas cv(1400, 560, kWhite);
  cv.text((1400 - Canvas::text_width(title, 2)) / 2, 6, title, kBlack, 2);
  std::vector<Series> lengths, deviations;
  for (const Method m : kAllMethods) {
    Series l{std::string(planner::verify::to_string(m)),     method_color(m), {}, {}, {}, {},
             m == Method::CmaRaw || m == Method::CmaPaperRaw};
    Series d = l;
    for (const planner::verify::Summary& s : summaries) {
      if (s.method != m) continue;
      if (s.length.count > 0) {
        l.x.push_back(s.obstacles);
        l.y.push_back(s.length.mean);
        l.lo.push_back(s.length.min);
        l.hi.push_back(s.length.max);
      }
      if (s.vs_astar.count > 0) {
        d.x.push_back(s.obstacles);
        d.y.push_back(s.vs_astar.mean);
        d.lo.push_back(s.vs_astar.min);
        d.hi.push_back(s.vs_astar.max);
      }
    }
    lengths.push_back(std::move(l));
    if (m != Method::AStar) deviations.push_back(std::move(d));
  }
  draw_chart(cv, 0, 30, 700, 530, "path length (mean, min..max)", "number of obstacles",
             "path length [cm]", lengths, true);
  draw_chart(cv, 700, 30, 700, 530, "deviation from A* (mean, min..max)", "number of obstacles",
             "deviation [%]", deviations, true);
  return cv;
}

Canvas field_figure(const planner::verify::InstanceResult& result,
                    const planner::verify::ProtocolOptions& o,
                    const std::vector<planner::verify::Method>& methods, std::string_view title,
                    planner::verify::Vec2 lo, planner::verify::Vec2 hi) {
  if (!((hi - lo).array() > 0).all()) {
    lo.setZero();
    hi = planner::verify::Vec2(o.field_width, o.field_height);
  }
  const double vw = hi.x() - lo.x(), vh = hi.y() - lo.y();
  const double scale = std::min(960.0 / vw, 720.0 / vh);
  const int legend_h = 16 + 14 * static_cast<int>(methods.size());
  const int fw = static_cast<int>(std::ceil(vw * scale));
  const int fh = static_cast<int>(std::ceil(vh * scale));
  const int x0 = 20, y0 = 36;
  Canvas cv(std::max(fw + 40, 700), fh + y0 + 20 + legend_h, kWhite);
  cv.text(x0, 8, title, kBlack, 2);
  const auto px = [&](const planner::verify::Vec2& p) {
    return std::pair<double, double>(x0 + (p.x() - lo.x()) * scale, y0 + (hi.y() - p.y()) * scale);
  };
  cv.rect(x0 - 1, y0 - 1, x0 + fw, y0 + fh, kBlack);
  char view_text[96];
  std::snprintf(view_text, sizeof view_text, "view %.0f..%.0f x %.0f..%.0f cm", lo.x(), hi.x(),
                lo.y(), hi.y());
  cv.text(x0 + fw - Canvas::text_width(view_text), y0 + fh + 4, view_text, kGrey);
  cv.clip(x0, y0, x0 + fw - 1, y0 + fh - 1);
  for (const planner::grid2d::ConvexPolygon& g :
       planner::verify::grown_obstacles(result.instance, o)) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& v : g.vertices_F) pts.push_back(px(v));
    cv.fill_polygon(pts, {200, 200, 200});
  }
  for (const planner::verify::Square& s : result.instance.squares) {
    const auto a = px(s.center_F + planner::verify::Vec2(-s.half, s.half));
    const auto b = px(s.center_F + planner::verify::Vec2(s.half, -s.half));
    cv.fill_rect(static_cast<int>(std::lround(a.first)), static_cast<int>(std::lround(a.second)),
                 static_cast<int>(std::lround(b.first)) - 1,
                 static_cast<int>(std::lround(b.second)) - 1, {90, 90, 90});
  }
  int ly = y0 + fh + 14;
  for (const planner::verify::Method m : methods) {
    const planner::verify::MethodResult& r = result.get(m);
    const Rgb c = method_color(m);
    const bool dashed =
        m == planner::verify::Method::CmaRaw || m == planner::verify::Method::CmaPaperRaw;
    cv.clip(x0, y0, x0 + fw - 1, y0 + fh - 1);
    for (std::size_t i = 1; i < r.path_F.size(); ++i) {
      const auto a = px(r.path_F[i - 1]);
      const auto b = px(r.path_F[i]);
      cv.line(a.first, a.second, b.first, b.second, c, 2.0, dashed ? 4.0 : 0.0);
    }
    cv.unclip();
    char buf[96];
    if (r.reached) {
      std::snprintf(buf, sizeof buf, "%-14s %8.2f cm", std::string(to_string(m)).c_str(), r.length);
    } else {
      std::snprintf(buf, sizeof buf, "%-14s did not arrive", std::string(to_string(m)).c_str());
    }
    cv.line(x0, ly + 3, x0 + 20, ly + 3, c, 2.0, dashed ? 3.0 : 0.0);
    cv.text(x0 + 28, ly, buf, kBlack);
    ly += 14;
  }
  cv.clip(x0, y0, x0 + fw - 1, y0 + fh - 1);
  const auto s = px(result.instance.start_F), g = px(result.instance.goal_F);
  cv.disc(s.first, s.second, 5, {0, 170, 0});
  cv.disc(g.first, g.second, 5, {220, 0, 0});
  cv.unclip();
  return cv;
}

}  // namespace cmasim::cli
