#pragma once
// Conservative screen rectangles of bodies: every pixel whose ray can meet the body at
// z_C >= near lies inside. Bodies straddling the near plane are clipped against it.
#include <Eigen/Geometry>

#include "cast_frame.hpp"

namespace cmasim::perception::detail {

// The box centre_B +- half_B in a body frame B at pose T_CB, clipped to z_C >= near.
PixelRect box_rect(const CastFrame& f, const Eigen::Isometry3d& T_CB,
                   const Eigen::Vector3d& centre_B, const Eigen::Vector3d& half_B);

// The same box's pixels row by row: those within a pixel of its projected hull.
PixelSpans box_spans(const CastFrame& f, const Eigen::Isometry3d& T_CB,
                     const Eigen::Vector3d& centre_B, const Eigen::Vector3d& half_B);

// The sphere of radius r about c_C: exact tangent bounds when it lies wholly beyond the near
// plane, else the clipped bounds of its enclosing cube.
PixelRect sphere_rect(const CastFrame& f, const Eigen::Vector3d& c_C, double r);

// The convex polygon p_C[0..n) (a triangle) clipped to z_C >= near, row by row.
PixelSpans polygon_spans(const CastFrame& f, const Eigen::Vector3d* p_C, int n);

}  // namespace cmasim::perception::detail
