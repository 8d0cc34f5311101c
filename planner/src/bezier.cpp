#include "cmasim/planner/bezier.hpp"

#include <cmath>

namespace cmasim::planner {

double binomial(int n, int i) {
  if (i < 0 || i > n) return 0.0;
  double c = 1.0;
  for (int j = 1; j <= i; ++j) c = c * (n - i + j) / j;
  return std::round(c);
}

void bernstein_weights(int k, double t, double* w) {
  for (int i = 0; i <= k; ++i) w[i] = binomial(k, i) * std::pow(1.0 - t, k - i) * std::pow(t, i);
}

Vec3 bezier_point(std::span<const Vec3> P, double t) {
  if (P.empty()) return Vec3::Zero();
  const int k = static_cast<int>(P.size()) - 1;
  if (k > kMaxBezierOrder) return P.back();
  double w[kMaxBezierOrder + 1];
  bernstein_weights(k, t, w);
  Vec3 p = Vec3::Zero();
  for (int i = 0; i <= k; ++i) p += w[i] * P[i];
  return p;
}

}  // namespace cmasim::planner
