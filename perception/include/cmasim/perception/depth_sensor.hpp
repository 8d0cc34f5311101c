#pragma once
// DepthSensor: a simulated Kinect V1. Each capture takes a depth frame of the world from the IR
// camera and one from the IR projector (for shadows; both through depth_renderer.hpp), then
// applies, in the order they arise in the device:
//   1. projector shadows: a pixel whose surface point the projector cannot see reads 0 (the
//      projector is turned by a random sub-pixel angle per frame, see capture());
//   2. edge fattening (optional): the block matcher's window makes foreground grow by r px;
//   3. lateral jitter (optional): each pixel resamples a neighbour offset by N(0, sigma^2) px;
//   4. disparity noise and quantisation (noise: realistic, see depth_noise.hpp);
//   5. range: outside [0.8, 4.0] m reads 0 (no return).
// It only renders and measures: it holds no knowledge of what it sees (the blob pipeline gets
// the frame and nothing else). After the first capture it allocates nothing.
#include <cstdint>
#include <memory>
#include <vector>

#include "cmasim/perception/depth_noise.hpp"
#include "cmasim/perception/depth_renderer.hpp"
#include "cmasim/perception/kinect.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

// One measured frame: Z-depth [m] per pixel (rows top-down, 0 = no return).
struct DepthFrame {
  std::int64_t index = 0;  // frame number of this sensor
  double t = 0.0;          // simulated time of the state it shows [s]
  int width = 0, height = 0;
  std::vector<float> z_m;  // width * height
  void resize(int w, int h) {
    width = w;
    height = h;
    z_m.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  }
  float at(int x, int y) const {
    return z_m[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(x)];
  }
};

class DepthSensor {
 public:
  // Creates the camera's and the projector's depth renderers. `spec` must outlive the sensor.
  // Throws std::runtime_error.
  DepthSensor(const WorldSpec& spec, int sensor_index);
  ~DepthSensor();
  DepthSensor(const DepthSensor&) = delete;
  DepthSensor& operator=(const DepthSensor&) = delete;

  // Renders and measures frame `frame_index` of `state`.
  void capture(const SimState& state, std::int64_t frame_index, DepthFrame& out);

  const SensorSpec& spec() const { return sensor_; }
  const Intrinsics& intrinsics() const { return k_; }
  const Eigen::Isometry3d& pose_WC() const { return T_WC_; }
  const DisparityNoise& noise() const { return noise_; }
  // Z-depth of the empty arena (floor, walls, ceiling) per pixel [m], computed once by ray
  // casting: the room is a known map, like a background frame taken before a run.
  const std::vector<float>& background() const { return background_; }

  // The stages, public for tests; each works in place on a width x height image. They use the
  // sensor's own row buffers: one call at a time per sensor.
  // Shadows against a projector depth image taken from T_WP (default: the nominal projector
  // pose), of the projector's intrinsics.
  void apply_shadows(std::vector<float>& z, const std::vector<float>& projector_z) const;
  void apply_shadows(std::vector<float>& z, const std::vector<float>& projector_z,
                     const Eigen::Isometry3d& T_WP) const;
  const Intrinsics& projector_intrinsics() const { return k_projector_; }
  const Eigen::Isometry3d& projector_pose_WP() const { return T_WP_; }
  static void fatten_edges(std::vector<float>& z, int width, int height, int radius,
                           std::vector<float>& scratch);
  void apply_noise(std::vector<float>& z, Xoshiro256& rng) const;
  void apply_range(std::vector<float>& z) const;

 private:
  SensorSpec sensor_;
  Intrinsics k_;
  Intrinsics k_projector_;
  Eigen::Isometry3d T_WC_, T_WP_;
  std::unique_ptr<DepthRenderer> camera_renderer_, projector_renderer_;
  DisparityNoise noise_;
  NormalTable normal_;
  // apply_noise's table of float(noise_.level_depth(i)), i < kNoiseLevels (depth_sensor.cpp),
  // and its buffers for a block of pixels.
  std::vector<float> level_z_;
  mutable std::vector<float> noise_deviates_;
  mutable std::vector<int> noise_index_;
  // apply_shadows: (x + 0.5 - cx) / fx per column, and per-row buffers of the projection.
  std::vector<double> ray_x_;
  mutable std::vector<int> row_index_;
  mutable std::vector<double> row_z_;
  std::vector<float> projector_depth_;
  std::vector<float> scratch_;
  std::vector<float> background_;
};

}  // namespace cmasim::perception
