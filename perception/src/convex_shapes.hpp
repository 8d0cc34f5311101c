#pragma once
// Exact ray casts of the closed analytic shapes, seen from outside (the renderer culls their back
// faces, so a camera inside one sees through it). Each writes the entry point's Z-depth into
// the z-buffer over the pixel spans `rect` where it is nearer than what is there and at least
// near_m.
#include <Eigen/Geometry>

#include "cast_frame.hpp"

namespace cmasim::perception::detail {

// Sphere of radius r about c_C.
void cast_sphere(const CastFrame& f, const PixelSpans& rect, const Eigen::Vector3d& c_C, double r);
// Box of half sizes half_B about the origin of B; T_BC is the camera's pose in B.
void cast_box(const CastFrame& f, const PixelSpans& rect, const Eigen::Isometry3d& T_BC,
              const Eigen::Vector3d& half_B);
// Cylinder of radius r along z_B, z_B in [-half_height, half_height].
void cast_cylinder(const CastFrame& f, const PixelSpans& rect, const Eigen::Isometry3d& T_BC,
                   double r, double half_height);

}  // namespace cmasim::perception::detail
