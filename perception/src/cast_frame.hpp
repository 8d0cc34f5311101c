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
  // Scratch for the row spans of one primitive at a time (k.height entries each).
  int* span_i0 = nullptr;
  int* span_i1 = nullptr;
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

// The pixels a primitive may cover: in each row j of [j0, j1], columns [i0[j], i1[j]]
// (inclusive; empty where i0[j] > i1[j]). The arrays are a CastFrame's scratch.
struct PixelSpans {
  int j0 = 0, j1 = -1;
  const int* i0 = nullptr;
  const int* i1 = nullptr;
  bool empty() const { return j0 > j1; }
};

// A rectangle as spans, in f's scratch.
inline PixelSpans spans_of(const CastFrame& f, const PixelRect& r) {
  if (r.empty()) return {};
  for (int j = r.j0; j <= r.j1; ++j) {
    f.span_i0[j] = r.i0;
    f.span_i1[j] = r.i1;
  }
  return {r.j0, r.j1, f.span_i0, f.span_i1};
}

// What a z-buffer pixel holding `old` (0 = nothing yet) holds after a surface at Z-depth t:
// the nearer of the two, where t >= near (anything less, or NaN, is no surface). A select,
// not a branch, so that pixel loops vectorise.
inline float merged(float old, double t, double near) {
  const float f = static_cast<float>(t);
  return t >= near && (old == 0.0f || f < old) ? f : old;
}

}  // namespace cmasim::perception::detail
