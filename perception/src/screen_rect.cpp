// Screen rectangles: project what lies beyond the near plane, and where an edge crosses the
// near plane, the crossing point. The image of a convex body beyond the plane is the convex hull
// of those points' images (a perspective map keeps lines straight for z > 0).
#include "screen_rect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cmasim::perception::detail {
namespace {

constexpr int kSmallRect = 256;  // [px]

// The images of a convex body's hull points (its corners beyond the near plane and its edges'
// crossings of it): a box gives at most 8 + 12.
struct Bounds {
  static constexpr int kMax = 24;
  // A point without default member initialisers: the arrays here are written before they are
  // read, and zeroing them for every triangle of a mesh would cost more than the triangle.
  struct Point {
    double u, v;
  };
  Point p[kMax];
  int n = 0;
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
  void add(const Intrinsics& k, const Eigen::Vector3d& x) {
    const PixelPoint q = project(k, x);
    u0 = std::min(u0, q.u);
    u1 = std::max(u1, q.u);
    v0 = std::min(v0, q.v);
    v1 = std::max(v1, q.v);
    if (n < kMax) p[n++] = {q.u, q.v};
  }
  PixelRect rect(const Intrinsics& k) const {
    return n > 0 ? pixels_covering(k, u0, u1, v0, v1) : PixelRect{};
  }
  // Row by row, the pixels whose centres lie within a pixel of the points' convex hull (the
  // hull's extent over the row's band [j, j + 1], widened by one column each side), in f's
  // scratch. Non-finite points give the rectangle (the whole image for NaN).
  PixelSpans spans(const CastFrame& f) {
    const PixelRect r = rect(f.k);
    if (r.empty()) return {};
    // A small rectangle is cheaper to visit whole than to trim row by row.
    if ((r.i1 - r.i0 + 1) * (r.j1 - r.j0 + 1) <= kSmallRect) return spans_of(f, r);
    if (!std::isfinite(u0) || !std::isfinite(u1) || !std::isfinite(v0) || !std::isfinite(v1)) {
      return spans_of(f, r);
    }
    // Convex hull, counter-clockwise (Andrew's monotone chain).
    std::sort(p, p + n, [](const Point& a, const Point& b) {
      return a.u < b.u || (a.u == b.u && a.v < b.v);
    });
    auto cross = [](const Point& o, const Point& a, const Point& b) {
      return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
    };
    Point h[2 * kMax];
    int m = 0;
    for (int i = 0; i < n; ++i) {
      while (m >= 2 && cross(h[m - 2], h[m - 1], p[i]) <= 0.0) --m;
      h[m++] = p[i];
    }
    for (int i = n - 2, lower = m + 1; i >= 0; --i) {
      while (m >= lower && cross(h[m - 2], h[m - 1], p[i]) <= 0.0) --m;
      h[m++] = p[i];
    }
    if (m > 1) --m;  // the last point is the first again
    const int w = f.k.width;
    for (int j = r.j0; j <= r.j1; ++j) {
      const double b0 = j, b1 = j + 1.0;
      double xl = std::numeric_limits<double>::infinity(), xr = -xl;
      for (int e = 0; e < m; ++e) {
        const Point& a = h[e];
        const Point& c = h[(e + 1) % m];
        if (a.v >= b0 && a.v <= b1) {
          xl = std::min(xl, a.u);
          xr = std::max(xr, a.u);
        }
        for (const double y : {b0, b1}) {
          if ((a.v < y) != (c.v < y)) {
            const double x = a.u + (y - a.v) * (c.u - a.u) / (c.v - a.v);
            xl = std::min(xl, x);
            xr = std::max(xr, x);
          }
        }
      }
      if (xl <= xr) {
        f.span_i0[j] = static_cast<int>(std::clamp(std::ceil(xl - 0.5) - 1.0, 0.0, 1.0 * w));
        f.span_i1[j] = static_cast<int>(std::clamp(std::floor(xr - 0.5) + 1.0, -1.0, w - 1.0));
      } else {
        f.span_i0[j] = 0;
        f.span_i1[j] = -1;
      }
    }
    return {r.j0, r.j1, f.span_i0, f.span_i1};
  }
};

// Adds a's projection if it is beyond the near plane, and the crossing point of segment a-b.
void add_edge(Bounds& b, const CastFrame& f, const Eigen::Vector3d& a, const Eigen::Vector3d& c) {
  const bool a_in = a.z() >= f.near_m, c_in = c.z() >= f.near_m;
  if (a_in != c_in) {
    const double s = (f.near_m - a.z()) / (c.z() - a.z());
    Eigen::Vector3d p = a + s * (c - a);
    p.z() = f.near_m;
    b.add(f.k, p);
  }
}

}  // namespace

namespace {
Bounds box_bounds(const CastFrame& f, const Eigen::Isometry3d& T_CB,
                  const Eigen::Vector3d& centre_B, const Eigen::Vector3d& half_B) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    c[i] = T_CB * (centre_B + s.cwiseProduct(half_B));
  }
  Bounds b;
  for (int i = 0; i < 8; ++i) {
    if (c[i].z() >= f.near_m) b.add(f.k, c[i]);
    for (int bit = 1; bit < 8; bit <<= 1) {
      if ((i & bit) == 0) add_edge(b, f, c[i], c[i | bit]);
    }
  }
  return b;
}
}  // namespace

PixelRect box_rect(const CastFrame& f, const Eigen::Isometry3d& T_CB,
                   const Eigen::Vector3d& centre_B, const Eigen::Vector3d& half_B) {
  return box_bounds(f, T_CB, centre_B, half_B).rect(f.k);
}

PixelSpans box_spans(const CastFrame& f, const Eigen::Isometry3d& T_CB,
                     const Eigen::Vector3d& centre_B, const Eigen::Vector3d& half_B) {
  return box_bounds(f, T_CB, centre_B, half_B).spans(f);
}

PixelRect sphere_rect(const CastFrame& f, const Eigen::Vector3d& c_C, double r) {
  const double z = c_C.z();
  if (z + r < f.near_m) return {};
  if (z - r <= f.near_m) {
    return box_rect(f, Eigen::Isometry3d::Identity(), c_C, Eigen::Vector3d::Constant(r));
  }
  // Tangent lines x = m z from the eye to the circle (x, z) of radius r:
  // m = (x z +- r sqrt(x^2 + z^2 - r^2)) / (z^2 - r^2), and the same for y.
  const double den = z * z - r * r;
  auto span = [&](double x, double& m0, double& m1) {
    const double s = r * std::sqrt(std::max(0.0, x * x + den));
    m0 = (x * z - s) / den;
    m1 = (x * z + s) / den;
  };
  double mx0, mx1, my0, my1;
  span(c_C.x(), mx0, mx1);
  span(c_C.y(), my0, my1);
  const Intrinsics& k = f.k;
  return pixels_covering(k, k.cx + k.fx * mx0, k.cx + k.fx * mx1, k.cy + k.fy * my0,
                         k.cy + k.fy * my1);
}

PixelSpans polygon_spans(const CastFrame& f, const Eigen::Vector3d* p_C, int n) {
  Bounds b;
  for (int i = 0; i < n; ++i) {
    if (p_C[i].z() >= f.near_m) b.add(f.k, p_C[i]);
    add_edge(b, f, p_C[i], p_C[(i + 1) % n]);
  }
  return b.spans(f);
}

}  // namespace cmasim::perception::detail
