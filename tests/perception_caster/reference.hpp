#pragma once
// Closed-form references for the caster tests, written independently of perception/src: each
// intersects one ray with one shape by its faces (planes, a quadric) and reports how close the
// ray passes to an edge or silhouette, so tests can leave out the pixels where the answer is a
// matter of rounding.
#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "cmasim/perception/pinhole.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception::test {

using namespace pinhole;

struct RefHit {
  double z = 0.0;  // Z-depth of the nearest front-facing hit, 0 = none
  // How far [m] the ray passes from a silhouette or face edge at that hit (or, for a miss,
  // from the shape's outline); pixels below a threshold are ambiguous.
  double margin = std::numeric_limits<double>::infinity();
};

// The ray from the eye (origin of C) along d_C (unit Z) against shapes posed by T_CB.
RefHit ref_sphere(const Eigen::Vector3d& d_C, const Eigen::Vector3d& c_C, double r);
RefHit ref_box(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_CB,
               const Eigen::Vector3d& size);
RefHit ref_cylinder(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_CB, double r,
                    double height);
// Both sides of every triangle (Moller-Trumbore); margin: distance to the nearest triangle edge
// of the hit (only where it is a silhouette of the ray's neighbourhood can that matter).
RefHit ref_mesh(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_CB, const MeshData& mesh);
// The arena [0, size], each face seen only from the side its normal (into the room) points to;
// margin: the distance of the hit from its face's edges (from inside, only at the room's edges).
RefHit ref_arena(const Eigen::Vector3d& d_C, const Eigen::Isometry3d& T_WC,
                 const Eigen::Vector3d& size);

// The nearer of two hits (0 = none).
RefHit nearer(const RefHit& a, const RefHit& b);

// The arena and every obstacle of `w` (a mesh obstacle by its triangles, or the box of its size
// if its mesh is missing) at its spec pose, seen from T_WC;
// a body's hit nearer than near_m is dropped (a near plane clips it away).
RefHit ref_world(const Eigen::Vector3d& d_C, const WorldSpec& w, const Eigen::Isometry3d& T_WC,
                 double near_m = 0.0);

// The rigid pose (p, q).
Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);

// Kinect V1 intrinsics (issue 12) in cmasim's convention.
Intrinsics kinect_intrinsics();
// A camera at eye_W looking straight down (x_C along +x_W, y_C along -y_W, z_C along -z_W).
Eigen::Isometry3d looking_down(const Eigen::Vector3d& eye_W);
// A camera at eye_W looking at target_W with z_W up (as render::pose_WC builds it).
Eigen::Isometry3d looking_at(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W);

// A cube mesh of side s centred on its frame's origin (12 triangles, outward winding).
MeshData cube_mesh(double s);

}  // namespace cmasim::perception::test
