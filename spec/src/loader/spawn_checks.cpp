#include "loader/spawn_checks.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::loader {
namespace {

// Signed distance to an axis-aligned box of half extents h centred at the origin.
double box_distance(const Vec3& q, const Vec3& h) {
  const Vec3 d = q.cwiseAbs() - h;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

}  // namespace

int grid_columns(int count) {
  int cols = 1;
  while (static_cast<long long>(cols) * cols < count) ++cols;
  return cols;
}

Vec3 grid_offset(int i, int count, double spacing) {
  const int cols = grid_columns(count);
  return Vec3((i % cols) * spacing, (i / cols) * spacing, 0.0);
}

double distance_to_obstacle(const ObstacleSpec& o, const std::vector<MeshData>& meshes,
                            const Vec3& p_W) {
  const Vec3 q = o.q_WO.conjugate() * (p_W - o.p_WO);
  switch (o.shape) {
    case ShapeKind::Sphere:
      return q.norm() - o.radius;
    case ShapeKind::Box:
      return box_distance(q, 0.5 * o.size);
    case ShapeKind::Cylinder: {
      const double radial = std::sqrt(q.x() * q.x() + q.y() * q.y()) - o.radius;
      const double axial = std::abs(q.z()) - 0.5 * o.height;
      const double out_r = std::max(radial, 0.0), out_a = std::max(axial, 0.0);
      return std::sqrt(out_r * out_r + out_a * out_a) + std::min(std::max(radial, axial), 0.0);
    }
    case ShapeKind::Mesh: {
      if (o.mesh < 0 || o.mesh >= static_cast<int>(meshes.size())) return 1e300;
      const MeshData& m = meshes[o.mesh];
      const Vec3 centre = 0.5 * (m.aabb_min + m.aabb_max);
      return box_distance(q - centre, 0.5 * (m.aabb_max - m.aabb_min));
    }
  }
  return 1e300;
}

bool inside_arena(const ArenaSpec& arena, const Vec3& p, double radius) {
  return (p.array() >= radius).all() && (p.array() <= arena.size.array() - radius).all();
}

}  // namespace cmasim::loader
