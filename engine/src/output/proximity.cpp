#include "output/proximity.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim {
namespace {

constexpr int kBits = 21;  // per axis: 2^21 cells, far more than any arena needs
constexpr std::int64_t kBias = std::int64_t{1} << (kBits - 1);

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  const std::uint64_t mask = (std::uint64_t{1} << kBits) - 1;
  return (static_cast<std::uint64_t>(x + kBias) & mask) << (2 * kBits) |
         (static_cast<std::uint64_t>(y + kBias) & mask) << kBits |
         (static_cast<std::uint64_t>(z + kBias) & mask);
}

struct Cell {
  std::int64_t x, y, z;
};
Cell cell_of(const Vec3& p, double size) {
  return {static_cast<std::int64_t>(std::floor(p.x() / size)),
          static_cast<std::int64_t>(std::floor(p.y() / size)),
          static_cast<std::int64_t>(std::floor(p.z() / size))};
}

}  // namespace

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
  // A cell at least as large as the search range (plus the largest obstacle and drone radii)
  // means the 27 cells around a drone hold every candidate.
  double max_drone_radius = 0.0;
  for (double r : drone_radius_) max_drone_radius = std::max(max_drone_radius, r);
  drone_cell_ = range_;
  obstacle_cell_ = range_ + max_obstacle_radius_ + max_drone_radius;
  drones_.resize(spec.drones.size());
  obstacles_.resize(spec.obstacles.size());
}

void Proximity::compute(const SimState& state, std::vector<double>& separation,
                        std::vector<double>& clearance) {
  const int n = static_cast<int>(state.drones.size());
  const int m = static_cast<int>(state.obstacles.size());
  separation.assign(n, kNone);
  clearance.assign(n, kNone);

  auto fill = [](std::vector<Entry>& grid, int count, double cell, auto&& position) {
    for (int i = 0; i < count; ++i) {
      const Cell c = cell_of(position(i), cell);
      grid[i] = {pack(c.x, c.y, c.z), i};
    }
    std::sort(grid.begin(), grid.end(), [](const Entry& a, const Entry& b) {
      return a.key < b.key || (a.key == b.key && a.index < b.index);
    });
  };
  // Keys order cells by x, then y, then z, so the three z-neighbours of a column are one run.
  auto visit = [](const std::vector<Entry>& grid, const Vec3& p, double cell, auto&& f) {
    const Cell c = cell_of(p, cell);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::uint64_t lo = pack(c.x + dx, c.y + dy, c.z - 1);
        const std::uint64_t hi = pack(c.x + dx, c.y + dy, c.z + 1);
        auto it = std::lower_bound(grid.begin(), grid.end(), lo,
                                   [](const Entry& e, std::uint64_t k) { return e.key < k; });
        for (; it != grid.end() && it->key <= hi; ++it) f(it->index);
      }
  };

  fill(drones_, n, drone_cell_, [&](int i) { return state.drones[i].p_WB; });
  fill(obstacles_, m, obstacle_cell_, [&](int i) { return state.obstacles[i].p_WO; });
  for (int i = 0; i < n; ++i) {
    const Vec3& p = state.drones[i].p_WB;
    visit(drones_, p, drone_cell_, [&](int j) {
      if (j == i) return;
      const double d2 = (state.drones[j].p_WB - p).squaredNorm();
      if (d2 <= range_ * range_) separation[i] = std::min(separation[i], std::sqrt(d2));
    });
    visit(obstacles_, p, obstacle_cell_, [&](int j) {
      // Cheap reject: the obstacle's bounding sphere is out of range.
      const double reach = range_ + drone_radius_[i] + obstacle_radius_[j];
      if ((state.obstacles[j].p_WO - p).squaredNorm() > reach * reach) return;
      const double d = obstacle_surface_distance(spec_, spec_.obstacles[j], state.obstacles[j], p) -
                       drone_radius_[i];
      if (d <= range_) clearance[i] = std::min(clearance[i], d);
    });
  }
}

}  // namespace cmasim
