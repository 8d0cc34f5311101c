// Screen rectangles: project what lies beyond the near plane, and where an edge crosses the
// near plane, the crossing point. The image of a convex body beyond the plane is the convex hull
// of those points' images (a perspective map keeps lines straight for z > 0).
#include "screen_rect.hpp"

#include <array>
#include <limits>

namespace cmasim::perception::detail {
namespace {

struct Bounds {
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
  bool any = false;
  void add(const Intrinsics& k, const Eigen::Vector3d& p) {
    const PixelPoint q = project(k, p);
    u0 = std::min(u0, q.u);
    u1 = std::max(u1, q.u);
    v0 = std::min(v0, q.v);
    v1 = std::max(v1, q.v);
    any = true;
  }
  PixelRect rect(const Intrinsics& k) const {
    return any ? pixels_covering(k, u0, u1, v0, v1) : PixelRect{};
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

PixelRect box_rect(const CastFrame& f, const Eigen::Isometry3d& T_CB,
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
  return b.rect(f.k);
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

PixelRect polygon_rect(const CastFrame& f, const Eigen::Vector3d* p_C, int n) {
  Bounds b;
  for (int i = 0; i < n; ++i) {
    if (p_C[i].z() >= f.near_m) b.add(f.k, p_C[i]);
    add_edge(b, f, p_C[i], p_C[(i + 1) % n]);
  }
  return b.rect(f.k);
}

}  // namespace cmasim::perception::detail
