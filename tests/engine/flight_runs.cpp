#include "flight_runs.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "cmasim/spec/world_loader.hpp"

namespace cmasim::test {

std::string FlightRun::describe() const {
  std::ostringstream os;
  os << "reached " << all_reached << ", drone-obstacle " << drone_obstacle << ", drone-drone "
     << drone_drone << ", drone-arena " << drone_arena << ", t " << result.sim_time;
  for (const CommunityResult& c : result.communities)
    os << " | " << c.name << ": accel median " << c.flight.accel_median << ", sharp turns "
       << c.flight.sharp_turn_fraction << ", phi_corr " << c.phi_corr << ", phi_vel " << c.phi_vel
       << ", min separation " << c.min_separation << ", min clearance " << c.min_clearance;
  return os.str();
}

FlightRun run_flight(const std::string& world, const FlightRunOptions& options) {
  FlightRun run;
  Diagnostics diag;
  LoadOptions load;
  load.seed = options.seed;
  std::unique_ptr<const WorldSpec> loaded =
      world.find('\n') != std::string::npos
          ? load_world_text(world, "test.yaml", CMASIM_SOURCE_DIR, load, diag)
          : load_world_file(std::string(CMASIM_SOURCE_DIR) + "/" + world, load, diag);
  std::ostringstream os;
  diag.print(os);
  EXPECT_TRUE(loaded) << os.str();
  if (!loaded) return run;
  WorldSpec spec = *loaded;
  if (options.planner) {
    for (CommunitySpec& c : spec.communities) {
      planner::PlannerConfig p = planner::default_planner_config(*options.planner);
      p.rate = c.planner.rate;
      p.vmax = c.planner.vmax;
      c.planner = p;
    }
  }
  if (options.no_obstacles) spec.obstacles.clear();
  // The loader derived the guidance for the world as written; the simulation derives it anew
  // for the edited copy.
  if (options.planner || options.no_obstacles) spec.guidance.reset();
  RunOptions ro;
  run.result = run_world(spec, ro);
  run.drone_obstacle = run.result.collisions[static_cast<int>(ContactKind::DroneObstacle)];
  run.drone_drone = run.result.collisions[static_cast<int>(ContactKind::DroneDrone)];
  run.drone_arena = run.result.collisions[static_cast<int>(ContactKind::DroneArena)];
  run.all_reached = !run.result.communities.empty();
  for (const CommunityResult& c : run.result.communities) run.all_reached &= c.success;
  if (!run.result.communities.empty()) run.time_to_goal = run.result.communities[0].time_to_goal;
  return run;
}

}  // namespace cmasim::test
