#include "output/proximity.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim {

double obstacle_surface_distance(const WorldSpec& spec, const ObstacleSpec& o,
                                 const ObstacleState& s, const Vec3& p_W) {
  const Vec3 p_O = s.q_WO.conjugate() * (p_W - s.p_WO);
  auto box_distance = [](const Vec3& p, const Vec3& half) {
    const Vec3 q = p.cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  switch (o.shape) {
    case ShapeKind::Sphere:
      return p_O.norm() - o.radius;
    case ShapeKind::Box:
      return box_distance(p_O, 0.5 * o.size);
    case ShapeKind::Cylinder: {
      const double dr = std::hypot(p_O.x(), p_O.y()) - o.radius;
      const double dz = std::abs(p_O.z()) - 0.5 * o.height;
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
    }
    case ShapeKind::Mesh: {
      const MeshData& m = spec.meshes[o.mesh];
      const Vec3 centre = 0.5 * (m.aabb_min + m.aabb_max);
      return box_distance(p_O - centre, 0.5 * (m.aabb_max - m.aabb_min));
    }
  }
  return 0.0;
}

Proximity::Proximity(const WorldSpec& spec, double range) : spec_(spec), range_(range) {
  drone_radius_.reserve(spec.drones.size());
  for (const DroneSpec& d : spec.drones)
    drone_radius_.push_back(spec.models[d.model].bounding_radius());
  obstacle_radius_.reserve(spec.obstacles.size());
  for (const ObstacleSpec& o : spec.obstacles) {
    double r = 0.0;
    switch (o.shape) {
      case ShapeKind::Sphere:
        r = o.radius;
        break;
      case ShapeKind::Box:
        r = 0.5 * o.size.norm();
        break;
      case ShapeKind::Cylinder:
        r = std::hypot(o.radius, 0.5 * o.height);
        break;
      case ShapeKind::Mesh: {
        const MeshData& m = spec.meshes[o.mesh];
        r = m.aabb_min.cwiseAbs().cwiseMax(m.aabb_max.cwiseAbs()).norm();
        break;
      }
    }
    obstacle_radius_.push_back(r);
    max_obstacle_radius_ = std::max(max_obstacle_radius_, r);
  }
  // Cells as large as the search reach: a query box then spans at most 3 cells per axis.
  // (Measured on swarm-arena-v1: faster than cells twice as large, and than storing each item's
  // reach box in every cell it overlaps to look up one cell per query.)
  double max_drone_radius = 0.0;
  for (double r : drone_radius_) max_drone_radius = std::max(max_drone_radius, r);
  obstacle_reach_ = range_ + max_obstacle_radius_ + max_drone_radius;
  drone_p_W_.resize(spec.drones.size());
  obstacle_p_W_.resize(spec.obstacles.size());
  const std::size_t n = spec.drones.size(), m = spec.obstacles.size();
  drone_grid_.reserve(n, n, std::max<std::size_t>(1024, 4 * n) + 1);
  obstacle_grid_.reserve(m, m, std::max<std::size_t>(1024, 4 * m) + 1);
}

void Proximity::compute(const SimState& state, std::vector<double>& separation,
                        std::vector<double>& clearance) {
  const int n = static_cast<int>(state.drones.size());
  const int m = static_cast<int>(state.obstacles.size());
  separation.assign(n, kNone);
  clearance.assign(n, kNone);
  for (int i = 0; i < n; ++i) drone_p_W_[i] = state.drones[i].p_WB;
  for (int j = 0; j < m; ++j) obstacle_p_W_[j] = state.obstacles[j].p_WO;
  drone_grid_.build_points(drone_p_W_, range_, false);
  obstacle_grid_.build_points(obstacle_p_W_, obstacle_reach_, false);

  const Vec3 drone_box = Vec3::Constant(range_), obstacle_box = Vec3::Constant(obstacle_reach_);
  for (int i = 0; i < n; ++i) {
    const Vec3& p = drone_p_W_[i];
    drone_grid_.for_each_in_box(p - drone_box, p + drone_box, [&](int j) {
      if (j == i) return;
      const double d2 = (drone_p_W_[j] - p).squaredNorm();
      if (d2 <= range_ * range_) separation[i] = std::min(separation[i], std::sqrt(d2));
    });
    obstacle_grid_.for_each_in_box(p - obstacle_box, p + obstacle_box, [&](int j) {
      // Cheap reject: the obstacle's bounding sphere is out of range.
      const double reach = range_ + drone_radius_[i] + obstacle_radius_[j];
      if ((obstacle_p_W_[j] - p).squaredNorm() > reach * reach) return;
      const double d = obstacle_surface_distance(spec_, spec_.obstacles[j], state.obstacles[j], p) -
                       drone_radius_[i];
      if (d <= range_) clearance[i] = std::min(clearance[i], d);
    });
  }
}

}  // namespace cmasim
