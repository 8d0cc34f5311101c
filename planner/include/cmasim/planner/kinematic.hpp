#pragma once
// Kinematic mode: a physics-free harness that runs any Planner over a list of point agents and
// obstacles. Each tick every agent moves exactly along its setpoint (p += v dt); obstacles move at
// constant velocity and bounce elastically off the arena walls (their bounding sphere reflects).
// It records paths and reports path length, arrival, time, stalls and contacts. Used by the
// planner's regression tests and by the verification study (A*, Theta*, visibility graphs).
//
// Contacts are judged at physical size: an agent touches an obstacle when the distance from its
// centre to the obstacle's exact shape is below its radius, and another agent when the centre
// distance is below the sum of radii. In planar mode z is ignored everywhere.
#include <functional>
#include <memory>
#include <vector>

#include "cmasim/planner/config.hpp"
#include "cmasim/planner/planner.hpp"
#include "cmasim/planner/types.hpp"

namespace cmasim::planner::kinematic {

struct Agent {
  Vec3 start_W = Vec3::Zero();  // [m]
  Vec3 goal_W = Vec3::Zero();   // [m]
  double radius = 0.05;         // body radius used for contacts and real-body planning [m]
  int community = 0;            // index into Scenario::planners
};

struct Scenario {
  ArenaBounds arena{Vec3::Zero(), Vec3(24.0, 18.0, 10.0)};
  std::vector<Agent> agents;
  // Static (and `fixed`, the geometry a geodesic-guided cma routes around) when v_W is zero.
  std::vector<ObstacleState> obstacles;
  // One config per community (index = Agent::community); used by the default factory.
  std::vector<PlannerConfig> planners;
  double tolerance = 0.25;        // an agent within this distance of its goal has arrived [m]
  double dt = 1.0 / 48.0;         // planner period = kinematic step [s]
  double duration = 120.0;        // simulated time limit [s]
  bool planar = false;            // 2D: z is ignored (contacts, bounces); setpoint z is dropped
  bool freeze_on_arrival = true;  // an arrived agent stops and stays put (the paper terminates)
  bool record_paths = true;       // keep every agent's position per tick in the result
};

struct AgentResult {
  bool arrived = false;
  double arrival_time = -1.0;  // first time inside the tolerance [s], -1 if never
  double path_length = 0.0;    // sum of |p_{n+1} - p_n| until arrival (or the end) [m]
  int stall_ticks = 0;         // ticks whose status was Stalled or Escaping
  int braking_ticks = 0;       // ticks whose status was Braking
  int contact_ticks = 0;       // ticks in contact with an obstacle or another agent
  // Smallest surface distance to any obstacle or agent [m]; negative while touching (bottoms out
  // at -radius when the centre is inside an obstacle).
  double min_clearance = 0.0;
  double max_speed = 0.0;    // largest setpoint speed seen [m/s]
  int outside_ticks = 0;     // ticks with the body not fully inside the arena
  std::vector<Vec3> path_W;  // positions per tick, start included (if record_paths)
};

struct Result {
  std::vector<AgentResult> agents;
  bool all_arrived = false;
  double makespan = -1.0;         // time the last agent arrived [s], -1 unless all arrived
  int contact_ticks = 0;          // sum over agents
  int ticks = 0;                  // ticks simulated
  double min_clearance = 0.0;     // over all agents [m]
  bool invalid_setpoint = false;  // some setpoint was non-finite (the agent was held instead)
};

// Builds the planner of one community. The default builds make_planner(scenario.planners[c], n).
using PlannerFactory = std::function<std::unique_ptr<Planner>(int community, int member_count)>;

// Steps a scenario tick by tick; exposes the snapshot so callers can inspect or draw it.
class Simulator {
 public:
  explicit Simulator(Scenario scenario, PlannerFactory factory = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Advances one tick: plans every community on one snapshot, then moves everything.
  // Returns false (and does nothing) once all agents arrived or the duration is over.
  bool step();

  Snapshot snapshot() const;     // valid until the next step()
  const Result& result() const;  // running totals; complete after step() returned false
  const std::vector<PlanStatus>& statuses() const;  // per agent, from the last tick
  double time() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs a scenario to the end.
Result run(const Scenario& scenario, const PlannerFactory& factory = {});

// Length of a polyline [m].
double path_length(const std::vector<Vec3>& path_W);

}  // namespace cmasim::planner::kinematic
