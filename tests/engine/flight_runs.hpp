#pragma once
// Full-physics runs of shipped worlds for the flight tests: load, optionally change the planner
// type or seed, run without files, and summarise what the targets of issue 11 look at.
#include <optional>
#include <string>

#include "cmasim/planner/config.hpp"
#include "cmasim/recording/run.hpp"

namespace cmasim::test {

struct FlightRun {
  RunResult result;
  bool all_reached = false;
  int drone_obstacle = 0, drone_drone = 0, drone_arena = 0;
  // A drone that touched a wall, the floor or the ceiling has crashed: not clean either.
  bool clean() const {
    return all_reached && drone_obstacle == 0 && drone_drone == 0 && drone_arena == 0;
  }
  double time_to_goal = -1.0;    // the last member's of the first community [s]
  std::string describe() const;  // one line for failure messages
};

struct FlightRunOptions {
  std::optional<std::uint64_t> seed;
  std::optional<planner::PlannerType> planner;  // every community's planner type (keys kept)
  bool no_obstacles = false;
};

inline FlightRunOptions seed_options(std::uint64_t seed) {
  FlightRunOptions o;
  o.seed = seed;
  return o;
}
inline FlightRunOptions straight_options() {
  FlightRunOptions o;
  o.planner = planner::PlannerType::Straight;
  return o;
}

// A world file (relative to the source tree) or YAML text (if it contains a newline).
FlightRun run_flight(const std::string& world, const FlightRunOptions& options = {});

}  // namespace cmasim::test
