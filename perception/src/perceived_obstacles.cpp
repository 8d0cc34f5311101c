#include "cmasim/perception/perceived_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cmasim::perception {

Detection to_detection(const Blob& blob, const Vec3& eye_W, PerceivedShape shape) {
  Detection d;
  d.radius = std::sqrt(blob.area_m2 / std::numbers::pi);
  d.top_z = blob.p_W.z();
  d.weight = blob.area_px;
  if (shape == PerceivedShape::Sphere) {
    const Vec3 ray = (blob.p_W - eye_W).normalized();
    d.p_W = blob.p_W + d.radius * ray;
  } else {
    d.p_W = Vec3(blob.p_W.x(), blob.p_W.y(), 0.5 * std::max(blob.p_W.z(), 0.0));
  }
  return d;
}

planner::ObstacleState to_planner_obstacle(const Track& tr, double t, PerceivedShape shape,
                                           double margin) {
  planner::ObstacleState o;
  const double r = tr.radius + margin;
  o.p_W = tr.p_W + tr.v_W * std::max(0.0, t - tr.last_t);
  o.v_W = tr.v_W;
  if (shape == PerceivedShape::Sphere) {
    o.shape = planner::ObstacleShape::Sphere;
    o.half_extents_O = Vec3::Constant(r);
    o.bounding_radius = r;
  } else {
    o.shape = planner::ObstacleShape::Cylinder;
    const double half_h = 0.5 * std::max(tr.top_z, 1e-3);
    o.p_W.z() = half_h;
    o.half_extents_O = Vec3(r, r, half_h);
    o.bounding_radius = std::sqrt(r * r + half_h * half_h);
  }
  return o;
}

}  // namespace cmasim::perception
