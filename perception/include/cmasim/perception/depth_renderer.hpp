#pragma once
// DepthRenderer: the one place a depth frame is filled for a camera pose. Everything the
// simulated sensor measures starts here: Z-depth [m] along the optical axis z_C, rows
// top-down, 0 where the ray hits nothing (the sensor's own range cut comes later). The scene is the
// arena (floor, walls, ceiling), the obstacles and the drones at their true sizes, as `state` has
// them. make_depth_renderer() gives the CPU ray caster (depth_caster.hpp); another source (a GPU
// renderer, a recorded frame) fits behind the same interface.
#include <Eigen/Geometry>
#include <memory>
#include <span>

#include "cmasim/perception/kinect.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

class DepthRenderer {
 public:
  virtual ~DepthRenderer() = default;
  // Fills z_m (width * height values of the renderer's intrinsics) with the depth seen from the
  // optical frame T_WC. Allocates nothing after the first frame.
  virtual void render(const SimState& state, const Eigen::Isometry3d& T_WC,
                      std::span<float> z_m) = 0;
};

// The renderer the sensors use (the caster), for images of intrinsics `k`. `spec` must outlive
// it. Throws std::invalid_argument for intrinsics it cannot draw.
std::unique_ptr<DepthRenderer> make_depth_renderer(const WorldSpec& spec, const Intrinsics& k);

}  // namespace cmasim::perception
