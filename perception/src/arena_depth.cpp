// The arena: six rectangles, each a plane x_a = 0 or x_a = size_a with its normal into the room.
#include "arena_depth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vector_clones.hpp"

namespace cmasim::perception::detail {
namespace {

// The eye strictly inside the box: every ray leaves it through exactly one face, the one whose
// plane it meets first. For the ray t d (unit Z in C, d = R (a, b, 1) in W) that is
// t = min_a (bound_a - e_a) / d_a, bound_a = size_a if d_a > 0, else 0; equivalently
// 1/t = max_a max(d_a / (size_a - e_a), -d_a / e_a), where the wrong side's term is negative.
// Branch-free, one division a pixel (the compiler vectorises the inner loop; AVX2 where the CPU
// has it, the same bits: vector_clones.hpp).
CMASIM_VECTOR_CLONES void cast_from_inside(const CastFrame& f, const Eigen::Vector3d& size,
                                           const Eigen::Isometry3d& T_WC) {
  const Eigen::Vector3d e = T_WC.translation();
  const Eigen::Matrix3d& R = T_WC.linear();
  double up[3], down[3];  // 1 / (size_a - e_a) > 0, -1 / e_a < 0
  for (int a = 0; a < 3; ++a) {
    up[a] = 1.0 / (size[a] - e[a]);
    down[a] = -1.0 / e[a];
  }
  const double rx0 = R(0, 0), rx1 = R(1, 0), rx2 = R(2, 0);
  const double near = f.near_m;
  const int w = f.k.width;
  for (int j = 0; j < f.k.height; ++j) {
    const double b = f.ray_y[j];
    const double c0 = R(0, 1) * b + R(0, 2), c1 = R(1, 1) * b + R(1, 2), c2 = R(2, 1) * b + R(2, 2);
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(w);
    const double* ray_x = f.ray_x;
    for (int i = 0; i < w; ++i) {
      const double a = ray_x[i];
      const double d0 = rx0 * a + c0, d1 = rx1 * a + c1, d2 = rx2 * a + c2;
      const double s0 = std::max(d0 * up[0], d0 * down[0]);
      const double s1 = std::max(d1 * up[1], d1 * down[1]);
      const double s2 = std::max(d2 * up[2], d2 * down[2]);
      const double t = 1.0 / std::max(s0, std::max(s1, s2));
      z[i] = t >= near ? static_cast<float>(t) : 0.0f;
    }
  }
}

// Anywhere else (the eye on or outside the box): the faces a ray enters through are seen from
// behind (culled); the one it leaves through is seen from the front. So a pixel reads the exit
// point tf of the slab intersection [tn, tf] of its ray with the box, if there is one.
void cast_from_outside(const CastFrame& f, const Eigen::Vector3d& size,
                       const Eigen::Isometry3d& T_WC) {
  const Eigen::Vector3d e = T_WC.translation();
  const Eigen::Matrix3d& R = T_WC.linear();
  const double near = f.near_m;
  for (int j = 0; j < f.k.height; ++j) {
    const double b = f.ray_y[j];
    const Eigen::Vector3d row = R.col(1) * b + R.col(2);
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(f.k.width);
    for (int i = 0; i < f.k.width; ++i) {
      const Eigen::Vector3d d = R.col(0) * f.ray_x[i] + row;  // ray in W, unit Z in C
      double tn = -std::numeric_limits<double>::infinity(), tf = -tn;
      for (int a = 0; a < 3; ++a) {
        const double inv = 1.0 / d[a];  // +-inf for a ray parallel to the faces
        const double t0 = -e[a] * inv, t1 = (size[a] - e[a]) * inv;
        // NaN (the eye on a face's plane, the ray in it): that face pair does not bound it.
        if (!std::isnan(t0) && !std::isnan(t1)) {
          tn = std::max(tn, std::min(t0, t1));
          tf = std::min(tf, std::max(t0, t1));
        }
      }
      z[i] = tn <= tf && tf >= near && std::isfinite(tf) ? static_cast<float>(tf) : 0.0f;
    }
  }
}

}  // namespace

void cast_arena(const CastFrame& f, const Eigen::Vector3d& size, const Eigen::Isometry3d& T_WC) {
  const Eigen::Vector3d e = T_WC.translation();
  if ((e.array() > 0.0).all() && (e.array() < size.array()).all()) {
    cast_from_inside(f, size, T_WC);
  } else {
    cast_from_outside(f, size, T_WC);
  }
}

}  // namespace cmasim::perception::detail
