#include "reference.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::perception::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A ray from the origin along d against the plane n.x = c (n unit), seen from the side n
// points to; hit if the eye is on that side and the ray goes towards the plane.
bool front_plane(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& n,
                 double c, double& t) {
  const double dn = d.dot(n);
  if (o.dot(n) - c <= 0.0 || dn >= 0.0) return false;
  t = (c - o.dot(n)) / dn;
  return t > 0.0;
}

}  // namespace

RefHit nearer(const RefHit& a, const RefHit& b) {
  if (a.z == 0.0) return b.z == 0.0 ? RefHit{0.0, std::min(a.margin, b.margin)} : b;
  if (b.z == 0.0) return a;
  return a.z <= b.z ? a : b;
}

RefHit ref_sphere(const Eigen::Vector3d& d_C, const Eigen::Vector3d& c_C, double r) {
  const Eigen::Vector3d u = d_C.normalized();
  const double along = u.dot(c_C);               // closest approach along the ray
  const double miss = (c_C - along * u).norm();  // distance of the centre from the ray
  RefHit h;
  h.margin = std::abs(miss - r);
  if (miss >= r || along <= 0.0 || c_C.norm() <= r) return h;
  const double range = along - std::sqrt(r * r - miss * miss);  // distance to the entry point
  h.z = range * u.z();
  return h;
}

RefHit ref_box(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_CB,
               const Eigen::Vector3d& size) {
  const Eigen::Isometry3d T_BC = T_CB.inverse();
  const Eigen::Vector3d o = T_BC.translation(), d = T_BC.linear() * d_C;
  RefHit h;
  for (int a = 0; a < 3; ++a) {
    for (int s = -1; s <= 1; s += 2) {
      const Eigen::Vector3d n = s * Eigen::Vector3d::Unit(a);
      double t = 0.0;
      if (!front_plane(o, d, n, 0.5 * size[a], t)) continue;
      const Eigen::Vector3d p = o + t * d;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      const double mb = 0.5 * size[b] - std::abs(p[b]), mc = 0.5 * size[c] - std::abs(p[c]);
      const double m = std::min(mb, mc);
      if (m < 0.0) {
        h.margin = std::min(h.margin, -m);
        continue;
      }
      if (h.z == 0.0 || t < h.z) {
        h.z = t;
        h.margin = m;
      }
    }
  }
  return h;  // t is Z: d_C has unit Z
}

RefHit ref_cylinder(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_CB, double r,
                    double height) {
  const Eigen::Isometry3d T_BC = T_CB.inverse();
  const Eigen::Vector3d o = T_BC.translation(), d = T_BC.linear() * d_C;
  const double hh = 0.5 * height;
  RefHit h;
  // Caps.
  for (int s = -1; s <= 1; s += 2) {
    double t = 0.0;
    if (!front_plane(o, d, s * Eigen::Vector3d::UnitZ(), hh, t)) continue;
    const Eigen::Vector3d p = o + t * d;
    const double m = r - std::hypot(p.x(), p.y());
    if (m < 0.0) {
      h.margin = std::min(h.margin, -m);
      continue;
    }
    if (h.z == 0.0 || t < h.z) h = {t, m};
  }
  // Side: the entry root of |o_xy + t d_xy| = r, if the eye is outside the circle.
  const double A = d.x() * d.x() + d.y() * d.y(), B = o.x() * d.x() + o.y() * d.y();
  const double C = o.x() * o.x() + o.y() * o.y() - r * r;
  if (A > 0.0 && C > 0.0) {
    const double disc = B * B - A * C;
    if (disc >= 0.0) {
      const double t = (-B - std::sqrt(disc)) / A;
      const double pz = o.z() + t * d.z();
      const double m = hh - std::abs(pz);
      if (t > 0.0) {
        if (m >= 0.0 && (h.z == 0.0 || t < h.z)) {
          h = {t, m};
          // A ray grazing the side: the distance of the axis from the ray, minus r.
          const Eigen::Vector2d dxy(d.x(), d.y());
          const double miss = std::abs(o.x() * d.y() - o.y() * d.x()) / dxy.norm();
          h.margin = std::min(h.margin, r - miss);
        } else if (m < 0.0) {
          h.margin = std::min(h.margin, -m);
        }
      }
    }
  }
  return h;  // t is Z: d_C has unit Z
}

RefHit ref_mesh(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_CB, const MeshData& mesh) {
  RefHit h;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d v0 = T_CB * mesh.vertices[tri[0]], v1 = T_CB * mesh.vertices[tri[1]],
                          v2 = T_CB * mesh.vertices[tri[2]];
    const Eigen::Vector3d e1 = v1 - v0, e2 = v2 - v0;
    const Eigen::Vector3d p = d_C.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d s = -v0;
    const double u = s.dot(p) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d_C.dot(q) / det;
    const double t = e2.dot(q) / det;
    // Distance to the nearest edge, from the barycentric coordinates and the edge lengths.
    const double w = 1.0 - u - v;
    const double m = std::min({u * e1.norm(), v * e2.norm(), w * (v2 - v1).norm()});
    if (u < 0.0 || v < 0.0 || w < 0.0 || t <= 0.0) {
      if (t > 0.0) h.margin = std::min(h.margin, std::abs(std::min({u, v, w})) * e1.norm());
      continue;
    }
    if (h.z == 0.0 || t < h.z) h.z = t;
    h.margin = std::min(h.margin, m);
  }
  return h;
}

RefHit ref_arena(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_WC,
                 const Eigen::Vector3d& size) {
  const Eigen::Vector3d d = T_WC.linear() * d_C, e = T_WC.translation();
  // Each face by its plane, seen from the side its normal (into the room) points to: x_a = 0
  // with normal +a, x_a = size_a with normal -a (n.p = -size_a).
  RefHit h;
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d n = (s == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(a);
      double t = 0.0;
      if (!front_plane(e, d, n, s == 0 ? 0.0 : -size[a], t)) continue;
      const Eigen::Vector3d p = e + t * d;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      const double m = std::min({p[b], size[b] - p[b], p[c], size[c] - p[c]});
      if (m < 0.0) {
        h.margin = std::min(h.margin, -m);
        continue;
      }
      if (h.z == 0.0 || t < h.z) {
        h.z = t;
        h.margin = std::min(h.margin, m);
      }
    }
  }
  return h;  // t is Z: d_C has unit Z
}

Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

RefHit ref_world(const Eigen::Vector3d& d_C, const WorldSpec& w, const Eigen::Isometry3d& T_WC,
                 double near_m) {
  RefHit h = ref_arena(d_C, T_WC, w.arena.size);
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  for (const ObstacleSpec& o : w.obstacles) {
    const Eigen::Isometry3d T_CO = T_CW * pose(o.p_WO, o.q_WO);
    RefHit b;
    switch (o.shape) {
      case ShapeKind::Sphere:
        b = ref_sphere(d_C, T_CO.translation(), o.radius);
        break;
      case ShapeKind::Box:
        b = ref_box(d_C, T_CO, o.size);
        break;
      case ShapeKind::Cylinder:
        b = ref_cylinder(d_C, T_CO, o.radius, o.height);
        break;
      case ShapeKind::Mesh:
        if (o.mesh < 0 || o.mesh >= static_cast<int>(w.meshes.size())) {
          b = ref_box(d_C, T_CO, o.size);  // as the renderer draws a missing mesh
        } else {
          b = ref_mesh(d_C, T_CO, w.meshes[static_cast<std::size_t>(o.mesh)]);
        }
        break;
    }
    if (b.z > 0.0 && b.z < near_m) b.z = 0.0;
    h = nearer(h, b);
  }
  return h;
}

Intrinsics kinect_intrinsics() {
  return from_integer_centre_convention(575.8157, 575.8157, 319.5, 239.5, 640, 480);
}

Eigen::Isometry3d looking_down(const Eigen::Vector3d& eye_W) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = -Eigen::Vector3d::UnitY();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  T.linear() = R;
  T.translation() = eye_W;
  return T;
}

Eigen::Isometry3d looking_at(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W) {
  const Eigen::Vector3d f = (target_W - eye_W).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = s;
  T.linear().col(1) = -u;
  T.linear().col(2) = f;
  T.translation() = eye_W;
  return T;
}

MeshData cube_mesh(double s) {
  MeshData m;
  m.path = "<cube>";
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? 0.5 * s : -0.5 * s, (i & 2) ? 0.5 * s : -0.5 * s,
                            (i & 4) ? 0.5 * s : -0.5 * s);
  }
  // Two triangles a face.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[1]),
                           static_cast<std::uint32_t>(f[2])});
    m.triangles.push_back({static_cast<std::uint32_t>(f[0]), static_cast<std::uint32_t>(f[2]),
                           static_cast<std::uint32_t>(f[3])});
  }
  m.aabb_min = Eigen::Vector3d::Constant(-0.5 * s);
  m.aabb_max = Eigen::Vector3d::Constant(0.5 * s);
  return m;
}

}  // namespace cmasim::perception::test
