#pragma once
// The arena's faces into a z-buffer.
#include <Eigen/Geometry>

#include "cast_frame.hpp"

namespace cmasim::perception::detail {

// The box [0, size] seen from inside: each face only from the side its normal points into the
// room (the renderer's room quads, back faces culled). T_WC: the camera's pose in W. Writes every
// pixel of f.z (0 where no face is seen): the arena comes first.
void cast_arena(const CastFrame& f, const Eigen::Vector3d& size, const Eigen::Isometry3d& T_WC);

}  // namespace cmasim::perception::detail
