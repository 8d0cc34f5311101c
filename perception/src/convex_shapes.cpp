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

// Visits every pixel of rect with the ray direction in B (d_B = R_BC d_C, affine in the ray).
template <typename PerPixel>
void for_each_ray_B(const CastFrame& f, const PixelRect& rect, const Eigen::Matrix3d& R_BC,
                    PerPixel&& per_pixel) {
  const Eigen::Vector3d cx = R_BC.col(0), cy = R_BC.col(1), cz = R_BC.col(2);
  for (int j = rect.j0; j <= rect.j1; ++j) {
    const Eigen::Vector3d row = cy * f.ray_y[j] + cz;
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(f.k.width);
    for (int i = rect.i0; i <= rect.i1; ++i) {
      const double a = f.ray_x[i];
      per_pixel(Eigen::Vector3d(cx.x() * a + row.x(), cx.y() * a + row.y(), cx.z() * a + row.z()),
                z[i]);
    }
  }
}

}  // namespace

void cast_sphere(const CastFrame& f, const PixelRect& rect, const Eigen::Vector3d& c_C, double r) {
  // |t d - c|^2 = r^2: dd t^2 - 2 dc t + q = 0 with q = |c|^2 - r^2 > 0 outside the sphere.
  // The entry root is q / (dc + sqrt(dc^2 - dd q)) (no cancellation).
  const double q = c_C.squaredNorm() - r * r;
  if (!(q > 0.0)) return;  // the eye is inside: only back faces, culled
  const double X = c_C.x(), Y = c_C.y(), Z = c_C.z();
  for (int j = rect.j0; j <= rect.j1; ++j) {
    const double b = f.ray_y[j];
    const double row_dd = b * b + 1.0, row_dc = b * Y + Z;
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(f.k.width);
    for (int i = rect.i0; i <= rect.i1; ++i) {
      const double a = f.ray_x[i];
      const double dc = a * X + row_dc;
      const double disc = dc * dc - (a * a + row_dd) * q;
      if (disc < 0.0 || dc <= 0.0) continue;
      const double t = q / (dc + std::sqrt(disc));
      if (t >= f.near_m) keep_nearer(z[i], t);
    }
  }
}

void cast_box(const CastFrame& f, const PixelRect& rect, const Eigen::Isometry3d& T_BC,
              const Eigen::Vector3d& half_B) {
  const Eigen::Vector3d o = T_BC.translation();
  if ((o.cwiseAbs() - half_B).maxCoeff() <= 0.0) return;  // the eye is inside
  for_each_ray_B(f, rect, T_BC.linear(), [&](const Eigen::Vector3d& d, float& z) {
    double tn = -kInf, tf = kInf;
    slab(o.x(), d.x(), half_B.x(), tn, tf);
    slab(o.y(), d.y(), half_B.y(), tn, tf);
    slab(o.z(), d.z(), half_B.z(), tn, tf);
    if (tn <= tf && tn >= f.near_m) keep_nearer(z, tn);
  });
}

void cast_cylinder(const CastFrame& f, const PixelRect& rect, const Eigen::Isometry3d& T_BC,
                   double r, double half_height) {
  const Eigen::Vector3d o = T_BC.translation();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (c <= 0.0 && std::abs(o.z()) <= half_height) return;  // the eye is inside
  for_each_ray_B(f, rect, T_BC.linear(), [&](const Eigen::Vector3d& d, float& z) {
    double tn = -kInf, tf = kInf;
    slab(o.z(), d.z(), half_height, tn, tf);
    // Side: A t^2 + 2 B t + c = 0 (the infinite cylinder x^2 + y^2 = r^2).
    const double A = d.x() * d.x() + d.y() * d.y();
    const double B = o.x() * d.x() + o.y() * d.y();
    if (A > 0.0) {
      const double disc = B * B - A * c;
      if (disc < 0.0) return;
      const double s = std::sqrt(disc);
      // Roots (-B -+ s) / A, each from the form without cancellation.
      double t0, t1;
      if (B <= 0.0) {
        const double q = -B + s;
        if (!(q > 0.0)) return;  // B = 0 and a grazing ray through the eye: nothing
        t1 = q / A;
        t0 = c / q;
      } else {
        const double q = -B - s;
        t0 = q / A;
        t1 = c / q;
      }
      tn = std::max(tn, t0);
      tf = std::min(tf, t1);
    } else if (c > 0.0) {
      return;  // parallel to the axis, outside the circle
    }
    if (tn <= tf && tn >= f.near_m) keep_nearer(z, tn);
  });
}

}  // namespace cmasim::perception::detail
