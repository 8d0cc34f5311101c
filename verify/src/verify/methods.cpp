#include "cmasim/planner/verify/methods.hpp"

#include <algorithm>
#include <cmath>

#include "cmasim/planner/grid2d/visibility_graph.hpp"
#include "cmasim/planner/kinematic.hpp"

namespace cmasim::planner::verify {
namespace {

// The planner works in SI with defaults tuned for the 24 x 18 m default arena; the paper's
// 240 x 180 cm field is that arena at 1:10, so CMA flies it at 1 field cm = 0.1 m and keeps
// every default (vmax 1 m/s at 48 Hz: 0.21 cm of field per tick).
constexpr double kMetresPerCm = 0.1;

Vec3 to_world(const Vec2& p_F, double z) {
  return Vec3(p_F.x() * kMetresPerCm, p_F.y() * kMetresPerCm, z);
}

}  // namespace

std::string_view to_string(Method method) {
  switch (method) {
    case Method::Cma:
      return "cma";
    case Method::CmaRaw:
      return "cma-raw";
    case Method::CmaPaper:
      return "cma-paper";
    case Method::CmaPaperRaw:
      return "cma-paper-raw";
    case Method::AStar:
      return "astar";
    case Method::ThetaStar:
      return "thetastar";
    case Method::Optimum:
      return "optimum";
  }
  return "?";
}

bool is_cma(Method m) {
  return m == Method::Cma || m == Method::CmaRaw || m == Method::CmaPaper ||
         m == Method::CmaPaperRaw;
}

PlannerConfig cma_config(Method method, const ProtocolOptions& options) {
  const bool paper = method == Method::CmaPaper || method == Method::CmaPaperRaw;
  PlannerConfig c = default_planner_config(paper ? PlannerType::CmaPaper : PlannerType::Cma);
  if (method == Method::CmaRaw || method == Method::CmaPaperRaw) {
    c.interpolation = 0.0;
    c.bezier_order = 0;
  }
  c.planar = true;
  // The field is the default arena at 1:10, but its gaps are not: obstacles of 5 cm (0.5 m as
  // flown) a few cm apart. The guidance grid and its margin follow the field's scale (1 cm cells,
  // 0.5 cm margin beyond the clearance), or the margin alone would close gaps the optimum uses.
  c.guidance_cell = 0.1;
  c.guidance_margin = 0.05;
  // The protocol's walls bound the vehicle's centre, as they bound the optimum's path: they are
  // no obstacles (grown by the clearance) to `cma` either.
  c.arena_walls = false;
  if (options.cma_rate > 0) c.rate = options.cma_rate;
  return c;
}

std::vector<grid2d::ConvexPolygon> grown_obstacles(const Instance& instance,
                                                   const ProtocolOptions& options) {
  std::vector<grid2d::ConvexPolygon> out;
  out.reserve(instance.squares.size());
  for (const Square& s : instance.squares)
    out.push_back(grid2d::grow_square(s, options.clearance, options.arc_segments));
  return out;
}

grid2d::OccupancyGrid instance_grid(const Instance& instance, const ProtocolOptions& options) {
  const std::vector<grid2d::ConvexPolygon> grown = grown_obstacles(instance, options);
  return grid2d::rasterize(options.field_width, options.field_height, options.cell, grown);
}

bool in_contact(const Vec2& p_F, const BoxObstacle& b, double clearance) {
  const Vec2 d = (p_F - b.center_F).cwiseAbs() - b.half_F;
  const bool inside = d.x() < 0.0 && d.y() < 0.0;
  return inside || (clearance > 0.0 && d.cwiseMax(0.0).norm() < clearance);
}

MethodResult run_cma(const PlannerConfig& config, std::span<const BoxObstacle> boxes,
                     const Vec2& start_F, const Vec2& goal_F, const Vec2& field_F, double clearance,
                     const ProtocolOptions& options, bool keep_path) {
  kinematic::Scenario sc;
  constexpr double kZ = 0.5;  // any height: planar mode ignores z
  sc.arena = {Vec3::Zero(), Vec3(field_F.x() * kMetresPerCm, field_F.y() * kMetresPerCm, 1.0)};
  kinematic::Agent agent;
  agent.start_W = to_world(start_F, kZ);
  agent.goal_W = to_world(goal_F, kZ);
  agent.radius = clearance * kMetresPerCm;
  sc.agents.push_back(agent);
  for (const BoxObstacle& b : boxes) {
    ObstacleState o;
    o.shape = ObstacleShape::Box;
    o.p_W = to_world(b.center_F, kZ);
    o.half_extents_O = Vec3(b.half_F.x() * kMetresPerCm, b.half_F.y() * kMetresPerCm, kZ);
    o.bounding_radius = o.half_extents_O.norm();
    sc.obstacles.push_back(o);
  }
  sc.planners.push_back(config);
  sc.dt = 1.0 / config.rate;
  // At constant speed (no arrival ramp) a vehicle can step over a goal tolerance smaller than one
  // step; the tolerance is never below one step.
  sc.tolerance = std::max(options.tolerance * kMetresPerCm, config.vmax * sc.dt);
  const double straight_m = (goal_F - start_F).norm() * kMetresPerCm;
  sc.duration = options.time_factor * straight_m / config.vmax + 1.0;
  sc.planar = true;
  sc.freeze_on_arrival = true;
  sc.record_paths = true;
  const kinematic::Result r = kinematic::run(sc);
  const kinematic::AgentResult& a = r.agents.at(0);
  MethodResult m;
  m.reached = a.arrived;
  m.ticks = r.ticks;
  m.stall_ticks = a.stall_ticks;
  // Counted here rather than taken from the harness: a point vehicle (clearance 0) must still
  // count as colliding when it is inside a box.
  m.contact_ticks = 0;
  for (const Vec3& p_W : a.path_W) {
    const Vec2 p_F(p_W.x() / kMetresPerCm, p_W.y() / kMetresPerCm);
    for (const BoxObstacle& b : boxes) {
      if (in_contact(p_F, b, clearance)) {
        ++m.contact_ticks;
        break;
      }
    }
  }
  // Arrival is declared inside the tolerance; the last leg to the goal itself is added so every
  // planner's length runs from start to goal exactly.
  const Vec3 last_W = a.path_W.empty() ? agent.start_W : a.path_W.back();
  const Vec2 last_F(last_W.x() / kMetresPerCm, last_W.y() / kMetresPerCm);
  m.length = a.path_length / kMetresPerCm + (a.arrived ? (goal_F - last_F).norm() : 0.0);
  if (keep_path) {
    m.path_F.reserve(a.path_W.size() + 1);
    for (const Vec3& p : a.path_W)
      m.path_F.emplace_back(p.x() / kMetresPerCm, p.y() / kMetresPerCm);
    if (a.arrived) m.path_F.push_back(goal_F);
  }
  return m;
}

MethodResult run_method(Method method, const Instance& instance, const ProtocolOptions& options,
                        bool keep_path) {
  MethodResult m;
  if (is_cma(method)) {
    std::vector<BoxObstacle> boxes;
    for (const Square& s : instance.squares) boxes.push_back({s.center_F, Vec2(s.half, s.half)});
    m = run_cma(cma_config(method, options), boxes, instance.start_F, instance.goal_F,
                Vec2(options.field_width, options.field_height), options.clearance, options,
                keep_path);
  } else if (method == Method::Optimum) {
    const std::vector<grid2d::ConvexPolygon> grown = grown_obstacles(instance, options);
    const grid2d::VisibilityPath p =
        grid2d::visibility_shortest_path(grown, instance.start_F, instance.goal_F, Vec2::Zero(),
                                         Vec2(options.field_width, options.field_height));
    m.reached = p.found;
    m.length = p.length;
    if (keep_path) m.path_F = p.points_F;
  } else {
    const grid2d::OccupancyGrid grid = instance_grid(instance, options);
    const grid2d::Cell a = grid.cell_of(instance.start_F), b = grid.cell_of(instance.goal_F);
    const grid2d::GridPath p =
        method == Method::AStar ? grid2d::astar(grid, a, b) : grid2d::theta_star(grid, a, b);
    m.reached = p.found;
    m.length = p.length;
    if (keep_path) m.path_F = p.points_F;
  }
  m.method = method;
  return m;
}

InstanceResult run_instance(const Instance& instance, const ProtocolOptions& options,
                            bool keep_paths) {
  InstanceResult r{instance, {}};
  for (const Method m : kAllMethods)
    r.methods.push_back(run_method(m, instance, options, keep_paths));
  return r;
}

}  // namespace cmasim::planner::verify
