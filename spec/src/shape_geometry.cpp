#include "cmasim/spec/shape_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim {
namespace {

// Signed distance to the axis-aligned box of half extents h centred at the origin.
double box_distance(const Vec3& q, const Vec3& h) {
  const Vec3 d = q.cwiseAbs() - h;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

}  // namespace

ShapeGeometry derive_shape_geometry(const ObstacleSpec& o, const std::vector<MeshData>& meshes) {
  ShapeGeometry g;
  switch (o.shape) {
    case ShapeKind::Sphere:
      g.bounding_radius = o.radius;
      g.half_extents_O = Vec3::Constant(o.radius);
      break;
    case ShapeKind::Box:
      g.half_extents_O = 0.5 * o.size;
      g.bounding_radius = g.half_extents_O.norm();
      break;
    case ShapeKind::Cylinder:
      g.half_extents_O = Vec3(o.radius, o.radius, 0.5 * o.height);
      // sqrt, not hypot: IEEE-exact everywhere (hypot is not required to be correctly
      // rounded), so placement, spawn checks and the planner agree on every machine.
      g.bounding_radius = std::sqrt(o.radius * o.radius + 0.25 * o.height * o.height);
      break;
    case ShapeKind::Mesh: {
      if (o.mesh < 0 || o.mesh >= static_cast<int>(meshes.size())) return g;
      const MeshData& m = meshes[o.mesh];
      // The farthest vertex: the smallest sphere about the origin that holds every triangle.
      double r2 = 0.0;
      for (const Vec3& v : m.vertices) r2 = std::max(r2, v.squaredNorm());
      g.bounding_radius = std::sqrt(r2);
      g.half_extents_O = m.aabb_min.cwiseAbs().cwiseMax(m.aabb_max.cwiseAbs());
      g.box_centre_O = 0.5 * (m.aabb_min + m.aabb_max);
      g.box_half_O = 0.5 * (m.aabb_max - m.aabb_min);
      g.smallest_half_extent = g.box_half_O.minCoeff();
      return g;
    }
  }
  g.box_centre_O = Vec3::Zero();
  g.box_half_O = g.half_extents_O;
  g.smallest_half_extent = g.half_extents_O.minCoeff();
  return g;
}

double signed_distance_O(const ObstacleSpec& o, const Vec3& p_O) {
  switch (o.shape) {
    case ShapeKind::Sphere:
      return p_O.norm() - o.radius;
    case ShapeKind::Box:
      return box_distance(p_O, o.geometry.box_half_O);
    case ShapeKind::Cylinder: {
      const double radial = std::sqrt(p_O.x() * p_O.x() + p_O.y() * p_O.y()) - o.radius;
      const double axial = std::abs(p_O.z()) - 0.5 * o.height;
      const double out_r = std::max(radial, 0.0), out_a = std::max(axial, 0.0);
      return std::sqrt(out_r * out_r + out_a * out_a) + std::min(std::max(radial, axial), 0.0);
    }
    case ShapeKind::Mesh:
      // Every triangle lies in the vertices' bounding box and in their bounding sphere: the
      // distance to each is a lower bound of the distance to the mesh, and so is the larger.
      return std::max(box_distance(p_O - o.geometry.box_centre_O, o.geometry.box_half_O),
                      p_O.norm() - o.geometry.bounding_radius);
  }
  return 0.0;
}

Vec3 world_half_extents(const ObstacleSpec& o, const Quat& q_WO) {
  switch (o.shape) {
    case ShapeKind::Sphere:
      return Vec3::Constant(o.radius);
    case ShapeKind::Box:
    case ShapeKind::Cylinder:
      return q_WO.toRotationMatrix().cwiseAbs() * o.geometry.half_extents_O;
    case ShapeKind::Mesh:
      return Vec3::Constant(o.geometry.bounding_radius);
  }
  return Vec3::Zero();
}

planner::ObstacleShape planner_shape(ShapeKind shape) {
  switch (shape) {
    case ShapeKind::Sphere:
      return planner::ObstacleShape::Sphere;
    case ShapeKind::Cylinder:
      return planner::ObstacleShape::Cylinder;
    case ShapeKind::Box:
    case ShapeKind::Mesh:
      break;
  }
  return planner::ObstacleShape::Box;
}

}  // namespace cmasim
