#pragma once
// Limits on how much work and output a world asks for, checked by the loader before anything is
// allocated for the run: a typo such as `duration: 1e6` with `record: {rate: 10000}` must be
// refused with a message, not discovered when the disk is full (docs/world-format.md, Limits).
#include <cstddef>
#include <cstdint>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

// At 3 us per step (10 bodies) 1e9 steps are nearly an hour of wall time; more is a mistake.
inline constexpr double kMaxPhysicsSteps = 1e9;
// trajectory.csv and obstacles.csv together [bytes].
inline constexpr double kMaxOutputBytes = 100e9;

// The fewest bytes a trajectory.csv row can take (engine/src/output/trajectory_writer.cpp):
// every number at its fixed decimals with one integer digit and no sign, the commas and the
// newline. `community_field` is the CSV field of the community's name.
std::size_t min_trajectory_row_bytes(std::size_t community_field, int rotor_columns,
                                     int model_rotors);
// The same for an obstacles.csv row.
std::size_t min_obstacle_row_bytes();

struct RunSize {
  double steps = 0.0;   // physics steps
  double frames = 0.0;  // recorded frames (one at t = 0, then one per 1 / record.rate)
  double drones = 0.0, obstacles = 0.0;
  double trajectory_bytes = 0.0, obstacle_bytes = 0.0;  // lower bounds
  double output_bytes() const { return trajectory_bytes + obstacle_bytes; }
};

// Estimates the run from the world's duration, rates, communities (counts and models) and the
// number of obstacles after random blocks are expanded (which need not have happened yet).
RunSize estimate_run_size(const WorldSpec& w, long long obstacle_count);

}  // namespace cmasim::loader
