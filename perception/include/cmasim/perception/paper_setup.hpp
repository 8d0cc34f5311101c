#pragma once
// The seed paper's practical set-up as a world: a Kinect V1 looking straight down from 2.10 m
// onto the centre of the 240 x 180 cm field (Section 2.5, Fig. 8). Obstacles are boxes of
// 5 x 5 cm (25 cm^2) and 16 cm height, so their tops are at 1.94 m depth, in the paper's obstacle
// slice [1.94, 1.97] (Algorithm 8); the vehicle is a 10 cm tall cylinder, its top at 2.00 m, in
// the vehicle slice [2.00, 2.05]. Used by the tests and by `cmasim verify --figure11/--figure12`.
//
// Slices used here: obstacles [1.925, 1.97] m and vehicles [1.985, 2.05] m: the paper's far
// edges, near edges 15 mm in front of the tops (more than one quantisation step, 10.9 mm at
// 1.94 m and 11.6 mm at 2.00 m), so noisy tops stay inside.
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception::paper {

inline constexpr double kFieldX = 2.40, kFieldY = 1.80;  // [m]
inline constexpr double kCameraHeight = 2.10;            // [m]
inline constexpr double kObstacleSide = 0.05, kObstacleHeight = 0.16;
inline constexpr double kVehicleRadius = 0.025, kVehicleHeight = 0.10;
inline constexpr double kObstacleSliceNear = 1.925, kObstacleSliceFar = 1.97;
inline constexpr double kVehicleSliceNear = 1.985, kVehicleSliceFar = 2.05;

struct Setup {
  std::vector<Eigen::Vector2d> obstacles_xy;  // centres on the field [m]
  bool vehicle = false;
  Eigen::Vector2d vehicle_xy = Eigen::Vector2d::Zero();
  SensorNoise noise = SensorNoise::Ideal;
  bool shadows = false;
  int edge_fattening_px = 0;
  std::uint64_t seed = 1;
  double obstacle_side = kObstacleSide;
  double obstacle_height = kObstacleHeight;
};

// The world: arena = the field (2.40 x 1.80 x 2.50 m), the sensor over its centre; obstacles
// static boxes; the vehicle a static cylinder (obstacle index = obstacles_xy.size()).
WorldSpec make_world(const Setup& setup);

}  // namespace cmasim::perception::paper
