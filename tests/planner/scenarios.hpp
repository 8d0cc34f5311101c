#pragma once
// The failure modes of summed potential fields as kinematic scenarios. Each has a world file
// with the same geometry in worlds/scenarios/ (keep them in sync by hand).
// All bodies are centred at z = 1.5 and obstacles span the arena height, so every vector is
// horizontal; the planner runs in its 3D mode.
#include <cmath>
#include <cstdint>

#include "cmasim/planner/kinematic.hpp"

namespace cmasim::planner::scenarios {

inline constexpr double kDroneRadius = 0.06;  // Crazyflie-class bounding radius [m]
inline constexpr double kZ = 1.5;

inline ObstacleState sphere(Vec3 p, double r, Vec3 v = Vec3::Zero()) {
  ObstacleState o;
  o.shape = ObstacleShape::Sphere;
  o.p_W = p;
  o.v_W = v;
  o.half_extents_O = Vec3::Constant(r);
  o.bounding_radius = r;
  return o;
}
inline ObstacleState cylinder(Vec3 p, double r, double h) {
  ObstacleState o;
  o.shape = ObstacleShape::Cylinder;
  o.p_W = p;
  o.half_extents_O = Vec3(r, r, h / 2);
  o.bounding_radius = std::hypot(r, h / 2);
  return o;
}
inline ObstacleState box(Vec3 p, Vec3 size) {
  ObstacleState o;
  o.shape = ObstacleShape::Box;
  o.p_W = p;
  o.half_extents_O = size / 2;
  o.bounding_radius = (size / 2).norm();
  return o;
}

inline kinematic::Agent agent(Vec3 start, Vec3 goal, int community) {
  return kinematic::Agent{start, goal, kDroneRadius, community};
}

inline kinematic::Scenario base(const PlannerConfig& config, Vec3 arena, int communities) {
  kinematic::Scenario s;
  s.arena = ArenaBounds{Vec3::Zero(), arena};
  s.planners.assign(communities, config);
  s.duration = 90.0;
  return s;
}

// Two vehicles (separate communities) fly head-on along the same line.
inline kinematic::Scenario head_on(const PlannerConfig& c) {
  kinematic::Scenario s = base(c, Vec3(20, 10, 3), 2);
  s.agents = {agent({2, 5, kZ}, {18, 5, kZ}, 0), agent({18, 5, kZ}, {2, 5, kZ}, 1)};
  return s;
}

// A U-shaped trap open toward the vehicle; the goal is behind its base.
inline kinematic::Scenario u_trap(const PlannerConfig& c) {
  kinematic::Scenario s = base(c, Vec3(20, 12, 3), 1);
  s.agents = {agent({3, 6, kZ}, {17, 6, kZ}, 0)};
  s.obstacles = {box({10, 6, kZ}, {0.4, 4.4, 3}),   // base
                 box({8.5, 4, kZ}, {3.4, 0.4, 3}),  // arms
                 box({8.5, 8, kZ}, {3.4, 0.4, 3})};
  return s;
}

// A row of cylinders across the arena with one gap of 2.5 x allowance (surface to surface); a
// community of three (a 2-column grid 0.7 m apart, more than allowance + two radii) passes it. The
// other gaps are 5 cm (closed for the vehicles).
inline kinematic::Scenario gap(const PlannerConfig& c) {
  kinematic::Scenario s = base(c, Vec3(20, 11, 3), 1);
  const double r = 0.5, w = 2.5 * c.allowance, small = 0.05;
  for (int side = -1; side <= 1; side += 2)
    for (int k = 0; k < 5; ++k)
      s.obstacles.push_back(
          cylinder({10, 5.5 + side * (w / 2 + r + k * (2 * r + small)), kZ}, r, 3.0));
  // The world loader's grid: ceil(sqrt(3)) = 2 columns along x, rows along y.
  for (int k = 0; k < 3; ++k) {
    const Vec3 offset(0.7 * (k % 2), 0.7 * (k / 2), 0.0);
    s.agents.push_back(agent(Vec3(3, 4.8, kZ) + offset, Vec3(17, 4.8, kZ) + offset, 0));
  }
  return s;
}

// The goal lies 0.3 m from a sphere's surface, inside its field (field_weight 2).
inline kinematic::Scenario goal_near_obstacle(const PlannerConfig& c) {
  kinematic::Scenario s = base(c, Vec3(20, 10, 3), 1);
  s.obstacles = {sphere({15, 5, kZ}, 0.6)};
  s.agents = {agent({3, 5.2, kZ}, {15.9, 5, kZ}, 0)};
  return s;
}

// A community of four in a wide formation (2 x 2, 3 m apart; each goal keeps its start offset)
// with cohesion weighted twice the goal: near its goal each member is pulled inward, toward the
// others, harder than toward its goal.
inline kinematic::Scenario cohesion_vs_goal(const PlannerConfig& c) {
  PlannerConfig strong = c;
  strong.weights.cohesion = 2.0 * c.weights.goal;
  kinematic::Scenario s = base(strong, Vec3(20, 10, 3), 1);
  for (int k = 0; k < 4; ++k) {
    const Vec3 start(3 + 3.0 * (k % 2), 3.5 + 3.0 * (k / 2), kZ);
    s.agents.push_back(agent(start, start + Vec3(12, 0, 0), 0));
  }
  return s;
}

// A sphere crosses the vehicle's path at 3 x vmax, timed to meet it in the middle.
inline kinematic::Scenario fast_crosser(const PlannerConfig& c) {
  kinematic::Scenario s = base(c, Vec3(20, 50, 3), 1);
  const double speed = 3.0 * c.vmax;
  const double t_meet = 8.0 / c.vmax;  // when the vehicle would reach x = 10 flying straight
  s.obstacles = {sphere({10, 20 + speed * t_meet, kZ}, 0.5, {0, -speed, 0})};
  s.agents = {agent({2, 20, kZ}, {18, 20, kZ}, 0)};
  s.duration = 40.0;
  return s;
}

// Two communities of four swap sides head-on.
inline kinematic::Scenario swap_sides(const PlannerConfig& c) {
  kinematic::Scenario s = base(c, Vec3(20, 10, 3), 2);
  for (int k = 0; k < 4; ++k) {
    const double dx = 0.6 * (k % 2), dy = 0.6 * (k / 2) - 0.3;
    s.agents.push_back(agent({2 + dx, 5 + dy, kZ}, {17 + dx, 5 + dy, kZ}, 0));
    s.agents.push_back(agent({18 - dx, 5 + dy, kZ}, {3 - dx, 5 + dy, kZ}, 1));
  }
  return s;
}

// The paper's 3D room (worlds/default.yaml): five drones cross 24 x 18 x 10 m diagonally through
// a moving box and 18 spheres (r 0.3..0.7 m, 0.3..1 m/s, random headings) that bounce off the
// walls. `seed` draws the spheres (splitmix64; not the world loader's generator).
inline kinematic::Scenario room(const PlannerConfig& c, std::uint64_t seed) {
  auto uniform = [&seed] {
    std::uint64_t z = (seed += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  kinematic::Scenario s = base(c, Vec3(24, 18, 10), 1);
  s.freeze_on_arrival = false;  // parked drones keep planning (and dodging), as in the engine
  s.obstacles.push_back(box({12, 9, 5}, {1, 1, 2}));
  s.obstacles.back().v_W = Vec3(0.4, -0.3, 0.2);
  for (int k = 0; k < 18; ++k) {
    const double r = 0.3 + 0.4 * uniform();
    const Vec3 p(2 + 20 * uniform(), 2 + 14 * uniform(), 1 + 8 * uniform());
    const double speed = 0.3 + 0.7 * uniform(), heading = 6.283185307179586 * uniform();
    const double pitch = 3.141592653589793 * (uniform() - 0.5);
    s.obstacles.push_back(
        sphere(p, r,
               speed * Vec3(std::cos(heading) * std::cos(pitch),
                            std::sin(heading) * std::cos(pitch), std::sin(pitch))));
  }
  for (int k = 0; k < 5; ++k) {
    const Vec3 offset(0.5 * (k % 3), 0.5 * (k / 3), 0);
    s.agents.push_back(agent(Vec3(1.5, 1.5, 1.5) + offset, Vec3(21.5, 15.5, 8) + offset, 0));
  }
  return s;
}

}  // namespace cmasim::planner::scenarios
