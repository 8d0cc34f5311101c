#include "cmasim/planner/metrics.hpp"

namespace cmasim::planner {

double order_parameter(std::span<const Vec3> v_W) {
  Vec3 sum = Vec3::Zero();
  double n = 0.0;
  for (const Vec3& v : v_W) {
    const double s = v.norm();
    if (s > 0.0 && std::isfinite(s)) {
      sum += v / s;
      n += 1.0;
    }
  }
  if (n < 2.0) return 0.0;
  return (sum.squaredNorm() - n) / (n * (n - 1.0));
}

}  // namespace cmasim::planner
