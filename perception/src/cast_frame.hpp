#pragma once
// What every primitive's pixel loop shares: the image, the rays through the pixel centres, the
// near plane and the z-buffer being written.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "cmasim/perception/pinhole.hpp"

namespace cmasim::perception::detail {

using pinhole::Intrinsics;
using pinhole::PixelPoint;
using pinhole::project;

struct CastFrame {
  Intrinsics k;
  double near_m = 0.05;
  // The ray through pixel (i, j)'s centre, scaled to unit Z, is (ray_x[i], ray_y[j], 1) in C.
  const double* ray_x = nullptr;  // k.width entries
  const double* ray_y = nullptr;  // k.height entries
  float* z = nullptr;             // k.width * k.height, rows top-down; 0 = nothing yet
};

// Pixels [i0, i1] x [j0, j1], inclusive; empty when i0 > i1 or j0 > j1.
struct PixelRect {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;
  bool empty() const { return i0 > i1 || j0 > j1; }
};

inline PixelRect full_image(const Intrinsics& k) {
  return {0, k.width - 1, 0, k.height - 1};
}

// The pixels whose centres lie in [u0, u1] x [v0, v1] (continuous coordinates), widened by one
// pixel on each side so that rounding in the bounds can never lose a pixel. NaN bounds give the
// whole image (conservative).
inline PixelRect pixels_covering(const Intrinsics& k, double u0, double u1, double v0, double v1) {
  if (!(u0 <= u1) || !(v0 <= v1)) {
    if (std::isnan(u0) || std::isnan(u1) || std::isnan(v0) || std::isnan(v1)) return full_image(k);
    return {};
  }
  auto lo = [](double x, int n) {
    return static_cast<int>(std::clamp(std::ceil(x - 0.5) - 1.0, 0.0, static_cast<double>(n)));
  };
  auto hi = [](double x, int n) {
    return static_cast<int>(std::clamp(std::floor(x - 0.5) + 1.0, -1.0, n - 1.0));
  };
  return {lo(u0, k.width), hi(u1, k.width), lo(v0, k.height), hi(v1, k.height)};
}

// Keeps the nearer of what the z-buffer holds and a surface at Z-depth t (0 = nothing yet).
inline void keep_nearer(float& z, double t) {
  const float f = static_cast<float>(t);
  if (z == 0.0f || f < z) z = f;
}

}  // namespace cmasim::perception::detail
