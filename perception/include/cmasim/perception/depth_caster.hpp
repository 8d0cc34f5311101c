#pragma once
// DepthCaster: the Z-depth image a pinhole depth camera sees of a world, computed on the CPU by
// intersecting each pixel's ray with the scene: exact for the analytic shapes, deterministic,
// independent of OpenGL, and allocation-free after construction.
//
// What it sees is what render::Renderer draws into its depth buffer (render/src/renderer.cpp),
// minus the renderer's overlays (goal markers and trails, which a real sensor does not see):
//  - the arena's six faces seen from inside only (a face is seen from the side its normal points
//    into the room, like the renderer's back-face culling: from above the ceiling, the floor);
//  - every obstacle at its pose in the SimState (its spec pose if the state has none): spheres,
//    boxes and cylinders as exact surfaces, seen from outside only (closed shapes whose back
//    faces are culled); mesh obstacles by their triangles, from both sides; a mesh obstacle whose
//    mesh index is invalid is the box of its `size`, as the renderer draws it;
//  - every drone at its state pose (start position, level, if the state has none): its vehicle
//    model's render mesh, or else a cylinder (disc) of the collision radius and the collision
//    height (0.3 x radius if none), as the renderer draws it, at true size.
// The renderer tessellates spheres (20 x 12) and cylinders (20 sides); the caster intersects the
// exact surfaces, so on curved bodies it reads up to the tessellation's sagitta nearer.
//
// Output: z_C of the nearest surface on the ray through each pixel's centre (pixel_centre(),
// cmasim/perception/pinhole.hpp), rows top-down; 0 where no surface at z_C >= near_m is hit.
// Surfaces nearer than near_m are clipped away as by a GL near plane (what is behind shows).
//
// Cost: the background (arena and static obstacles, mass 0) is drawn for a camera pose and kept
// while the camera stands still (a camera that moves every cast, like a Kinect projector turned
// by a random sub-pixel angle each frame, redraws it: the arena from inside is one division a
// pixel). Each moving body then visits only the pixels within a pixel of its projected bounding
// box's convex hull, row by row (clipped at the near plane); meshes are rasterised triangle by
// triangle (homogeneous edge functions, exact plane depth per pixel). Pixel loops are
// branch-free and vectorised. Single-threaded. bench/perception_caster measures it: well under
// a millisecond a Kinect frame on the default world (Release, 2 cores).
//
// Use behind another interface (e.g. a sensor's depth renderer taking its own Intrinsics type
// with the same six fields): DepthCaster(spec, pinhole::Intrinsics{k.fx, k.fy, k.cx, k.cy,
// k.width, k.height}), then cast(state, T_WC, z).
#include <Eigen/Geometry>
#include <memory>
#include <span>

#include "cmasim/perception/pinhole.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

struct DepthCasterOptions {
  // Surfaces closer than this along z_C are not seen [m]; the renderer's cameras use 0.05 m.
  // Must be > 0. (A Kinect's own minimum range, 0.8 m, belongs to the sensor model.)
  double near_m = 0.05;
};

class DepthCaster {
 public:
  // Keeps a reference to `spec`, which must outlive the caster. Throws std::invalid_argument for
  // an image size outside [1, 16384] px, non-positive or non-finite focal lengths, a
  // non-finite principal point, or near_m <= 0.
  DepthCaster(const WorldSpec& spec, const pinhole::Intrinsics& k,
              const DepthCasterOptions& options = {});
  ~DepthCaster();
  DepthCaster(const DepthCaster&) = delete;
  DepthCaster& operator=(const DepthCaster&) = delete;
  DepthCaster(DepthCaster&&) noexcept;
  DepthCaster& operator=(DepthCaster&&) noexcept;

  // Writes the Z-depth image [m] of `state` seen from a camera whose optical frame C has pose
  // T_WC, into z_out (width * height floats, rows top-down). Allocates nothing. Throws
  // std::invalid_argument if z_out has another size. Same inputs, same bytes.
  void cast(const SimState& state, const Eigen::Isometry3d& T_WC, std::span<float> z_out);

  const pinhole::Intrinsics& intrinsics() const;
  std::size_t pixel_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cmasim::perception
