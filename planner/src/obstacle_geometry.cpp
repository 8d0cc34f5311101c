#include "cmasim/planner/obstacle_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cmasim::planner {
namespace {

// The query point in the obstacle frame O.
Vec3 to_local(const ObstacleState& o, const Vec3& p_W, bool planar) {
  Vec3 d_W = p_W - o.p_W;
  if (planar) d_W.z() = 0.0;
  return o.q_WO.conjugate() * d_W;
}

// A cylinder's radial distance: sqrt, not hypot (IEEE-exact everywhere, while hypot need not be
// correctly rounded), as in the spec's shape geometry, so every machine plans the same.
double radial(const Vec3& q_O) {
  return std::sqrt(q_O.x() * q_O.x() + q_O.y() * q_O.y());
}

Vec3 closest_local(const ObstacleState& o, const Vec3& q_O, double scale) {
  const Vec3 h = o.half_extents_O * scale;
  switch (o.shape) {
    case ObstacleShape::Sphere: {
      const double r = h.x();
      const double n = q_O.norm();
      return n <= r ? q_O : Vec3(q_O * (r / n));
    }
    case ObstacleShape::Box:
      return q_O.cwiseMax(-h).cwiseMin(h);
    case ObstacleShape::Cylinder: {
      Vec3 c = q_O;
      const double rho = radial(q_O);
      if (rho > h.x()) {
        c.x() *= h.x() / rho;
        c.y() *= h.x() / rho;
      }
      c.z() = std::clamp(q_O.z(), -h.z(), h.z());
      return c;
    }
  }
  return q_O;
}

}  // namespace

Vec3 closest_point_on_shape(const ObstacleState& o, const Vec3& p_W, double scale, bool planar) {
  const Vec3 q_O = to_local(o, p_W, planar);
  const Vec3 c_W = o.p_W + o.q_WO * closest_local(o, q_O, scale);
  // Planar: report the point at the query's height so differences stay horizontal.
  return planar ? Vec3(c_W.x(), c_W.y(), p_W.z()) : c_W;
}

double distance_to_shape(const ObstacleState& o, const Vec3& p_W, double scale, bool planar) {
  const Vec3 q_O = to_local(o, p_W, planar);
  return (q_O - closest_local(o, q_O, scale)).norm();
}

double shape_gauge(const ObstacleState& o, const Vec3& p_W, bool planar) {
  const Vec3 q_O = to_local(o, p_W, planar);
  const Vec3& h = o.half_extents_O;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto ratio = [&](double num, double den) {
    if (den > 0.0) return num / den;
    return num == 0.0 ? 0.0 : kInf;
  };
  switch (o.shape) {
    case ObstacleShape::Sphere:
      return ratio(q_O.norm(), h.x());
    case ObstacleShape::Box:
      return std::max({ratio(std::abs(q_O.x()), h.x()), ratio(std::abs(q_O.y()), h.y()),
                       ratio(std::abs(q_O.z()), h.z())});
    case ObstacleShape::Cylinder:
      return std::max(ratio(radial(q_O), h.x()), ratio(std::abs(q_O.z()), h.z()));
  }
  return kInf;
}

}  // namespace cmasim::planner
