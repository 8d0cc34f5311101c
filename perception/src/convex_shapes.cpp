// Ray casts of spheres, boxes and cylinders. The ray through pixel (i, j) is t * d_C with
// d_C = (ray_x[i], ray_y[j], 1), so the ray parameter t is the Z-depth itself.
#include "convex_shapes.hpp"

#include <cmath>
#include <limits>

namespace cmasim::perception::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab [-h, h] along one axis for the ray o + t d: narrows [tn, tf]. With d = 0 the division
// gives infinities of the right signs (inside the slab: no limit; outside: empty).
inline void slab(double o, double d, double h, double& tn, double& tf) {
  const double inv = 1.0 / d;
  const double t1 = (-h - o) * inv, t2 = (h - o) * inv;
  tn = std::max(tn, std::min(t1, t2));
  tf = std::min(tf, std::max(t1, t2));
}

// Casts every pixel of the spans: depth(dx, dy, dz) gets the ray direction in B (d_B = R_BC d_C,
// affine in the pixel) and returns the entry depth, or anything below near_m (0) for none.
// Everything per pixel is a select, not a branch: the loop vectorises.
template <typename Depth>
void cast_rays_B(const CastFrame& f, const PixelSpans& rect, const Eigen::Matrix3d& R_BC,
                 Depth&& depth) {
  const double ax = R_BC(0, 0), ay = R_BC(1, 0), az = R_BC(2, 0);
  const double near = f.near_m;
  const double* ray_x = f.ray_x;
  for (int j = rect.j0; j <= rect.j1; ++j) {
    const double b = f.ray_y[j];
    const double rx = R_BC(0, 1) * b + R_BC(0, 2), ry = R_BC(1, 1) * b + R_BC(1, 2),
                 rz = R_BC(2, 1) * b + R_BC(2, 2);
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(f.k.width);
    for (int i = rect.i0[j]; i <= rect.i1[j]; ++i) {
      const double a = ray_x[i];
      z[i] = merged(z[i], depth(ax * a + rx, ay * a + ry, az * a + rz), near);
    }
  }
}

}  // namespace

void cast_sphere(const CastFrame& f, const PixelSpans& rect, const Eigen::Vector3d& c_C, double r) {
  // |t d - c|^2 = r^2: dd t^2 - 2 dc t + q = 0 with q = |c|^2 - r^2 > 0 outside the sphere.
  // The entry root is q / (dc + sqrt(dc^2 - dd q)) (no cancellation); dc <= 0: behind the eye.
  const double q = c_C.squaredNorm() - r * r;
  if (!(q > 0.0)) return;  // the eye is inside: only back faces, culled
  const double X = c_C.x(), Y = c_C.y(), Z = c_C.z();
  const double near = f.near_m;
  for (int j = rect.j0; j <= rect.j1; ++j) {
    const double b = f.ray_y[j];
    const double row_dd = b * b + 1.0, row_dc = b * Y + Z;
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(f.k.width);
    for (int i = rect.i0[j]; i <= rect.i1[j]; ++i) {
      const double a = f.ray_x[i];
      const double dc = a * X + row_dc;
      const double disc = dc * dc - (a * a + row_dd) * q;
      const double t = q / (dc + std::sqrt(std::max(disc, 0.0)));
      z[i] = merged(z[i], disc >= 0.0 && dc > 0.0 ? t : 0.0, near);
    }
  }
}

void cast_box(const CastFrame& f, const PixelSpans& rect, const Eigen::Isometry3d& T_BC,
              const Eigen::Vector3d& half_B) {
  const Eigen::Vector3d o = T_BC.translation();
  if ((o.cwiseAbs() - half_B).maxCoeff() <= 0.0) return;  // the eye is inside
  const double ox = o.x(), oy = o.y(), oz = o.z();
  const double hx = half_B.x(), hy = half_B.y(), hz = half_B.z();
  cast_rays_B(f, rect, T_BC.linear(), [=](double dx, double dy, double dz) {
    double tn = -kInf, tf = kInf;
    slab(ox, dx, hx, tn, tf);
    slab(oy, dy, hy, tn, tf);
    slab(oz, dz, hz, tn, tf);
    return tn <= tf ? tn : 0.0;
  });
}

void cast_cylinder(const CastFrame& f, const PixelSpans& rect, const Eigen::Isometry3d& T_BC,
                   double r, double half_height) {
  const Eigen::Vector3d o = T_BC.translation();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (c <= 0.0 && std::abs(o.z()) <= half_height) return;  // the eye is inside
  const double ox = o.x(), oy = o.y(), oz = o.z();
  // A ray parallel to the axis (A = 0 below) meets the side nowhere: inside the circle it is
  // unbounded by it, outside it misses.
  const double parallel_lo = c <= 0.0 ? -kInf : kInf;
  cast_rays_B(f, rect, T_BC.linear(), [=](double dx, double dy, double dz) {
    double tn = -kInf, tf = kInf;
    slab(oz, dz, half_height, tn, tf);
    // Side: A t^2 + 2 B t + c = 0 (the infinite cylinder x^2 + y^2 = r^2). Its roots are q / A
    // and c / q with q = -(B + sign(B) sqrt(B^2 - A c)), both free of cancellation. A miss
    // (no real root, or the degenerate q = 0) sets the entry to +inf. Selects only: the loop
    // vectorises.
    const double A = dx * dx + dy * dy, B = ox * dx + oy * dy;
    const double disc = B * B - A * c;
    const double s = std::sqrt(std::max(disc, 0.0));
    const double q = B <= 0.0 ? s - B : -B - s;
    const double r1 = q / A, r2 = c / q;
    double lo = disc >= 0.0 && q != 0.0 ? std::min(r1, r2) : kInf;
    double hi = std::max(r1, r2);
    lo = A > 0.0 ? lo : parallel_lo;
    hi = A > 0.0 ? hi : kInf;
    tn = std::max(tn, lo);
    tf = std::min(tf, hi);
    return tn <= tf && tn < kInf ? tn : 0.0;
  });
}

}  // namespace cmasim::perception::detail
