#pragma once
// Proximity: for every drone, the nearest other drone (centre to centre) and the nearest
// obstacle surface, within a fixed search range, using the planner's uniform grid (a counting
// sort, O(N) per sample instead of all pairs). Buffers are sized once.
#include <limits>
#include <vector>

#include "cmasim/planner/spatial_hash.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

// Distance from point p_W to the surface of obstacle `o` at pose (p_WO, q_WO); negative inside.
double obstacle_surface_distance(const WorldSpec& spec, const ObstacleSpec& o,
                                 const ObstacleState& s, const Vec3& p_W);

class Proximity {
 public:
  static constexpr double kNone = std::numeric_limits<double>::infinity();

  Proximity(const WorldSpec& spec, double range);

  // separation[i]: distance from drone i's centre to the nearest other drone's centre [m];
  // clearance[i]: distance from drone i's bounding sphere to the nearest obstacle surface [m]
  // (negative when overlapping). kNone where nothing lies within `range`.
  void compute(const SimState& state, std::vector<double>& separation,
               std::vector<double>& clearance);
  double range() const { return range_; }

 private:
  const WorldSpec& spec_;
  double range_;
  double obstacle_reach_ = 0.0;  // range + largest obstacle and drone radii
  std::vector<double> drone_radius_;
  std::vector<double> obstacle_radius_;  // bounding spheres
  double max_obstacle_radius_ = 0.0;
  std::vector<Vec3> drone_p_W_, obstacle_p_W_;
  planner::SpatialHash drone_grid_, obstacle_grid_;
};

}  // namespace cmasim
