#pragma once
// Proximity: for every drone, the nearest other drone (centre to centre) and the nearest
// obstacle surface, within a fixed search range, using the planner's uniform grid (a counting
// sort, O(N) per sample instead of all pairs; obstacles by a nearest search in rings of cells
// that stops once nothing unvisited can be nearer). Buffers are sized once.
#include <limits>
#include <span>
#include <vector>

#include "cmasim/planner/spatial_hash.hpp"
#include "cmasim/spec/shape_geometry.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

class Proximity {
 public:
  static constexpr double kNone = std::numeric_limits<double>::infinity();

  Proximity(const WorldSpec& spec, double range);

  // separation[i]: distance from drone i's centre to the nearest other drone's centre [m];
  // clearance[i]: distance from drone i's bounding sphere to the nearest obstacle surface [m]
  // (negative when overlapping). kNone where nothing lies within `range`.
  // If `community_collisions` is not empty (one entry per community), it receives the number of
  // unordered pairs of drones of the same community, neither of them excluded by `skip` (one
  // flag per drone, or empty), whose centres are closer than the sum of their bounding radii.
  void compute(const SimState& state, std::vector<double>& separation,
               std::vector<double>& clearance, std::span<int> community_collisions = {},
               std::span<const char> skip = {});
  // Only the clearance (the same values as compute's), without the drone-drone search.
  void compute_clearance(const SimState& state, std::vector<double>& clearance);
  // Beyond the range, for the minima of summary.json and the flight plot, which have no cut-off:
  // drone i's clearance / separation in the state of the last compute_clearance / compute,
  // searched only as far as `limit` (the caller's minimum so far, or +inf), so a far drone costs
  // a search as wide as the distance it could still improve. kNone if nothing is nearer than
  // `limit` (or nothing exists to measure: no obstacle, no other drone).
  double nearest_clearance(const SimState& state, int i, double limit) const;
  double nearest_separation(int i, double limit) const;
  double range() const { return range_; }

 private:
  const WorldSpec& spec_;
  double range_;
  double obstacle_cell_ = 1.0;  // the obstacle grid's cell size [m]
  std::vector<double> drone_radius_;
  std::vector<double> obstacle_radius_;  // bounding spheres
  double max_obstacle_radius_ = 0.0;
  std::vector<Vec3> drone_p_W_, obstacle_p_W_;
  planner::SpatialHash drone_grid_, obstacle_grid_;
};

}  // namespace cmasim
