#include "raster.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cmasim::render::raster {
namespace {

void put(RgbaImage& img, int x, int y, const Color& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = img.at(x, y);
  for (int k = 0; k < 4; ++k) p[k] = c[k];
}

}  // namespace

void fill(RgbaImage& img, const Color& c) {
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4) {
    for (int k = 0; k < 4; ++k) img.rgba[i + k] = c[k];
  }
}

void fill_rect(RgbaImage& img, int x0, int y0, int x1, int y1, const Color& c) {
  for (int y = std::max(y0, 0); y <= std::min(y1, img.height - 1); ++y) {
    for (int x = std::max(x0, 0); x <= std::min(x1, img.width - 1); ++x) put(img, x, y, c);
  }
}

void line(RgbaImage& img, double x0, double y0, double x1, double y1, const Color& c,
          int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Clamp far-away endpoints so a wild value cannot make the loop long.
  const double lim = 4.0 * (img.width + img.height);
  x0 = std::clamp(x0, -lim, lim);
  x1 = std::clamp(x1, -lim, lim);
  y0 = std::clamp(y0, -lim, lim);
  y1 = std::clamp(y1, -lim, lim);
  // Bresenham between the endpoints' pixels: integer steps, so no pixel is skipped.
  int x = static_cast<int>(std::floor(x0)), y = static_cast<int>(std::floor(y0));
  const int xe = static_cast<int>(std::floor(x1)), ye = static_cast<int>(std::floor(y1));
  const int dx = std::abs(xe - x), dy = -std::abs(ye - y);
  const int sx = x < xe ? 1 : -1, sy = y < ye ? 1 : -1;
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  int err = dx + dy;
  for (;;) {
    for (int by = lo; by <= hi; ++by) {
      for (int bx = lo; bx <= hi; ++bx) put(img, x + bx, y + by, c);
    }
    if (x == xe && y == ye) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

void fill_polygon(RgbaImage& img, const std::vector<Eigen::Vector2d>& poly, const Color& c) {
  if (poly.size() < 3) return;
  double ymin = poly[0].y(), ymax = poly[0].y();
  for (const auto& p : poly) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const int y0 = std::max(0, static_cast<int>(std::floor(ymin)));
  const int y1 = std::min(img.height - 1, static_cast<int>(std::ceil(ymax)));
  std::vector<double> xs;
  for (int y = y0; y <= y1; ++y) {
    const double yc = y + 0.5;
    xs.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& a = poly[i];
      const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
      if ((a.y() <= yc) != (b.y() <= yc)) {
        xs.push_back(a.x() + (yc - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
      }
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
      const int xa = std::max(0, static_cast<int>(std::ceil(xs[i] - 0.5)));
      const int xb = std::min(img.width - 1, static_cast<int>(std::floor(xs[i + 1] - 0.5)));
      for (int x = xa; x <= xb; ++x) put(img, x, y, c);
    }
  }
}

void polygon_outline(RgbaImage& img, const std::vector<Eigen::Vector2d>& poly, const Color& c) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    line(img, a.x(), a.y(), b.x(), b.y(), c, 1);
  }
}

void circle(RgbaImage& img, double cx, double cy, double r, const Color& c, int thickness) {
  const int n = std::clamp(static_cast<int>(r * 2.0), 12, 720);
  for (int i = 0; i < n; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / n, a1 = 2.0 * std::numbers::pi * (i + 1) / n;
    line(img, cx + r * std::cos(a0), cy + r * std::sin(a0), cx + r * std::cos(a1),
         cy + r * std::sin(a1), c, thickness);
  }
}

}  // namespace cmasim::render::raster
