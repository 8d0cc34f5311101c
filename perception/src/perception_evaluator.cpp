#include "perception_evaluator.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::perception {

PerceptionEvaluator::PerceptionEvaluator(const WorldSpec& spec)
    : spec_(spec), hit_(spec.obstacles.size()), histogram_(kBins + 1, 0) {
  for (const ObstacleSpec& o : spec.obstacles) {
    // The top of the shape's own box above O (upright), and its horizontal reach: the smaller of
    // its bounding sphere and the half diagonal of its box in x, y.
    const ShapeGeometry& g = o.geometry;
    top_.push_back(g.box_centre_O.z() + g.box_half_O.z());
    radius_.push_back(std::min(g.bounding_radius, g.half_extents_O.head<2>().norm()));
  }
}

void PerceptionEvaluator::evaluate(const SimState& state, const SensorSpec& sensor,
                                   const Intrinsics& k, const Eigen::Isometry3d& T_WC,
                                   std::span<const Blob> blobs, std::span<int> match,
                                   std::span<double> error) {
  const std::size_t no = std::min(state.obstacles.size(), spec_.obstacles.size());
  std::fill(hit_.begin(), hit_.end(), 0);
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    match[i] = -1;
    error[i] = 0.0;
    if (blobs[i].cls != BlobClass::Obstacle) continue;
    double best = 1e300;
    for (std::size_t j = 0; j < no; ++j) {
      const Vec3& c = state.obstacles[j].p_WO;
      const double d = std::hypot(blobs[i].p_W.x() - c.x(), blobs[i].p_W.y() - c.y());
      if (d < radius_[j] + 0.05 && d < best) {
        best = d;
        match[i] = static_cast<int>(j);
      }
    }
    if (match[i] < 0) {
      ++false_blobs_;
      continue;
    }
    ++matched_;
    hit_[static_cast<std::size_t>(match[i])] = 1;
    error[i] = best;
    max_error_ = std::max(max_error_, best);
    ++histogram_[static_cast<std::size_t>(std::min<double>(kBins, std::floor(best / 1e-4)))];
  }
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  for (std::size_t j = 0; j < no; ++j) {
    const Vec3 top_W = state.obstacles[j].p_WO + Vec3(0, 0, top_[j]);
    const Vec3 p_C = T_CW * top_W;
    if (p_C.z() < kinect_v1::kRangeMinM || p_C.z() > kinect_v1::kRangeMaxM) continue;
    if (!sensor.obstacle_slice.enabled || p_C.z() < sensor.obstacle_slice.near_m ||
        p_C.z() > sensor.obstacle_slice.far_m)
      continue;
    const double u = k.cx + k.fx * p_C.x() / p_C.z(), v = k.cy + k.fy * p_C.y() / p_C.z();
    const double r = k.fx * radius_[j] / p_C.z();
    if (u - r < 0 || u + r > k.width || v - r < 0 || v + r > k.height) continue;
    ++in_view_;
    if (hit_[j]) ++detected_;
  }
}

double PerceptionEvaluator::error_quantile(double q) const {
  std::int64_t total = 0;
  for (std::int64_t c : histogram_) total += c;
  if (total == 0) return 0.0;
  const auto target = static_cast<std::int64_t>(std::ceil(q * static_cast<double>(total)));
  std::int64_t acc = 0;
  for (int b = 0; b <= kBins; ++b) {
    acc += histogram_[static_cast<std::size_t>(b)];
    if (acc >= target) return (b + 1) * 1e-4;  // upper edge of the bin
  }
  return kBins * 1e-4;
}

}  // namespace cmasim::perception
