#include "cmasim/planner/verify/grid_cma.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/planner/planner.hpp"

namespace cmasim::planner::verify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kZ = 0.5;  // any height: planar mode ignores z
// A move passing closer than this to a corner shared by two diagonally touching blocked cells
// goes through their zero-width gap [cells].
constexpr double kCornerEps = 1e-9;

}  // namespace

std::string_view to_string(GridEnd end) {
  switch (end) {
    case GridEnd::Arrived:
      return "arrived";
    case GridEnd::Wall:
      return "wall";
    case GridEnd::Stuck:
      return "stuck";
    case GridEnd::Oscillating:
      return "oscillating";
    case GridEnd::Timeout:
      return "timeout";
  }
  return "?";
}

struct GridCmaRunner::Impl {
  const grid2d::MovingAiMap& map;
  PlannerConfig config;
  GridCmaOptions options;
  int window = 2;  // half side of the presented window [cells]
  std::vector<ObstacleState> obstacles;
  // The map as the guidance sees it, and the field of the current scenario's goal: its
  // look-ahead is cma's goal direction (guidance: geodesic) and its distance the progress check.
  GuidanceGrid grid;
  NavigationField field;

  Impl(const grid2d::MovingAiMap& m, const PlannerConfig& c, const GridCmaOptions& o)
      : map(m), config(c), options(o) {
    // The planner's hash returns a box when x lies in its field's bounding box: centre within
    // bounding radius x field weight (+ the vehicle radius) of x. The window covers every
    // cell whose centre lies that close to any point of the vehicle's cell.
    const double reach = std::numbers::sqrt2 * 0.5 * config.field_weight;
    window = static_cast<int>(std::ceil(0.5 + reach)) + 1;
    obstacles.reserve(static_cast<std::size_t>((2 * window + 1) * (2 * window + 1)));
    // A map is at most kMaxMapSide^2 cells, which can exceed the guidance's limit: such a map is
    // flown with straight guidance (the grid stays empty).
    if (grid.reset(Vec3::Zero(), options.cell_m, map.width, map.height, 1, true).empty())
      for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x)
          if (map.is_blocked(x, y)) grid.set_blocked(x, y, 0, true);
  }

  bool blocked(int x, int y) const { return map.is_blocked(x, y); }

  Vec3 centre_W(int x, int y) const {
    return Vec3((x + 0.5) * options.cell_m, (y + 0.5) * options.cell_m, kZ);
  }

  // Settles the field over the cells around p_F [cells], which the planner's queries read.
  void settle_around(const grid2d::Vec2& p_F) {
    if (grid.empty()) return;
    const int cx = static_cast<int>(std::floor(p_F.x())),
              cy = static_cast<int>(std::floor(p_F.y()));
    for (int y = cy - 1; y <= cy + 1; ++y)
      for (int x = cx - 1; x <= cx + 1; ++x)
        if (grid.inside(x, y, 0) && !grid.blocked(x, y, 0)) field.settle(grid.index(x, y, 0));
  }

  // The blocked cells (and cells outside the map) around cell c, as unit boxes [m].
  void present(const grid2d::Cell& c) {
    obstacles.clear();
    const double s = options.cell_m;
    for (int y = c.y - window; y <= c.y + window; ++y)
      for (int x = c.x - window; x <= c.x + window; ++x) {
        if (!blocked(x, y)) continue;
        ObstacleState o;
        o.shape = ObstacleShape::Box;
        o.p_W = Vec3((x + 0.5) * s, (y + 0.5) * s, kZ);
        o.half_extents_O = Vec3(0.5 * s, 0.5 * s, kZ);
        // Planar: the field is the square's, so is the bounding circle (not the 3D box's).
        o.bounding_radius = std::numbers::sqrt2 * 0.5 * s;
        o.fixed = true;
        obstacles.push_back(o);
      }
  }

  // Does the segment a-b [cells] meet the open unit square of cell (x, y)?
  static bool meets_open_cell(const grid2d::Vec2& a, const grid2d::Vec2& b, int x, int y) {
    double t0 = 0.0, t1 = 1.0;
    const double lo[2] = {static_cast<double>(x), static_cast<double>(y)};
    for (int k = 0; k < 2; ++k) {
      const double p = a[k], d = b[k] - a[k];
      if (d == 0.0) {
        if (!(p > lo[k] && p < lo[k] + 1.0)) return false;
        continue;
      }
      double u = (lo[k] - p) / d, v = (lo[k] + 1.0 - p) / d;
      if (u > v) std::swap(u, v);
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
    }
    return t0 < t1;
  }

  bool enters(const grid2d::Vec2& a, const grid2d::Vec2& b) const {
    const int x0 = static_cast<int>(std::floor(std::min(a.x(), b.x()))) - 1;
    const int x1 = static_cast<int>(std::floor(std::max(a.x(), b.x()))) + 1;
    const int y0 = static_cast<int>(std::floor(std::min(a.y(), b.y()))) - 1;
    const int y1 = static_cast<int>(std::floor(std::max(a.y(), b.y()))) + 1;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (!blocked(x, y)) continue;
        if (meets_open_cell(a, b, x, y)) return true;
      }
    // Corner gaps: lattice points (X, Y) with blocked cells on one diagonal of the four around.
    const grid2d::Vec2 d = b - a;
    const double dd = d.squaredNorm();
    for (int Y = y0 + 1; Y <= y1; ++Y)
      for (int X = x0 + 1; X <= x1; ++X) {
        const bool diag1 = blocked(X - 1, Y - 1) && blocked(X, Y);
        const bool diag2 = blocked(X, Y - 1) && blocked(X - 1, Y);
        if (!diag1 && !diag2) continue;
        const grid2d::Vec2 q(X, Y);
        const double t = dd > 0.0 ? std::clamp((q - a).dot(d) / dd, 0.0, 1.0) : 0.0;
        if ((a + t * d - q).norm() < kCornerEps) return true;
      }
    return false;
  }
};

GridCmaRunner::GridCmaRunner(const grid2d::MovingAiMap& map, const PlannerConfig& config,
                             const GridCmaOptions& options)
    : impl_(std::make_unique<Impl>(map, config, options)) {
  impl_->config.planar = true;
}

GridCmaRunner::~GridCmaRunner() = default;

bool GridCmaRunner::move_enters_wall(const grid2d::Vec2& a_F, const grid2d::Vec2& b_F) const {
  return impl_->enters(a_F, b_F);
}

GridCmaResult GridCmaRunner::run(const grid2d::Cell& start, const grid2d::Cell& goal) {
  Impl& s = *impl_;
  const GridCmaOptions& o = s.options;
  const double cell = o.cell_m;
  GridCmaResult r;
  const grid2d::Vec2 start_F(start.x + 0.5, start.y + 0.5), goal_F(goal.x + 0.5, goal.y + 0.5);
  // One field per scenario, focused on its start and settled as far as the flight needs: the
  // planner's guidance and the progress check below read the same one.
  const bool guided =
      !s.grid.empty() && s.field.reset(&s.grid, s.centre_W(goal.x, goal.y)) == FieldStatus::Ready;
  if (guided) s.field.focus_on(s.centre_W(start.x, start.y));
  const auto geodesic_at = [&](const grid2d::Vec2& p) {
    const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
    if (s.blocked(x, y)) return kInf;
    if (!guided) return (p - goal_F).norm();  // a map past the guidance's limit
    const std::int64_t i = s.grid.index(x, y, 0);
    return s.field.settle(i) ? s.field.distance(i) / cell : kInf;
  };
  const double optimal = geodesic_at(start_F);
  const std::unique_ptr<Planner> planner = make_planner(s.config, 1);
  const NavigationField* field = guided ? &s.field : nullptr;
  planner->set_guidance(std::span<const NavigationField* const>(&field, 1));
  const ArenaBounds arena{Vec3::Zero(), Vec3(s.map.width * cell, s.map.height * cell, 1.0)};
  planner->prepare(arena, 1, s.obstacles.capacity());
  const double dt = 1.0 / s.config.rate;
  const double vmax = s.config.vmax;
  const double tolerance = std::max(o.tolerance_cells * cell, vmax * dt);
  const double budget =
      o.time_factor * (std::isfinite(optimal) ? optimal : 0.0) * cell / vmax + 10.0;
  AgentState agent;
  agent.p_W = Vec3(start_F.x() * cell, start_F.y() * cell, kZ);
  agent.radius = 0.0;  // a point vehicle, as the benchmark
  const Vec3 goal_W(goal_F.x() * cell, goal_F.y() * cell, kZ);
  const int member = 0;
  PlanOutput out;
  grid2d::Vec2 p_F = start_F;
  double best = optimal, t_best = 0.0, length_at_best = 0.0;
  r.best_remaining = optimal;
  if (o.keep_path) r.path_F.assign(1, p_F);
  double t = 0.0;
  while (true) {
    if ((p_F - goal_F).norm() * cell <= tolerance) {
      r.end = GridEnd::Arrived;
      r.reached = true;
      r.length += (goal_F - p_F).norm();
      if (o.keep_path) r.path_F.push_back(goal_F);
      break;
    }
    if (t >= budget) {
      r.end = GridEnd::Timeout;
      break;
    }
    if (t - t_best >= o.no_progress_s) {
      r.end = r.length - length_at_best < o.stuck_cells ? GridEnd::Stuck : GridEnd::Oscillating;
      break;
    }
    s.present({static_cast<int>(std::floor(p_F.x())), static_cast<int>(std::floor(p_F.y()))});
    if (guided) s.settle_around(p_F);
    const Snapshot snap{t, std::span<const AgentState>(&agent, 1), s.obstacles, arena};
    const CommunityTask task{std::span<const int>(&member, 1), std::span<const Vec3>(&goal_W, 1),
                             tolerance};
    planner->plan(snap, task, dt, std::span<PlanOutput>(&out, 1));
    Vec3 v = out.v_setpoint_W;
    v.z() = 0.0;
    if (!v.allFinite()) v.setZero();
    if (out.status == PlanStatus::Stalled || out.status == PlanStatus::Escaping) ++r.stall_ticks;
    const grid2d::Vec2 next_F = p_F + grid2d::Vec2(v.x(), v.y()) * (dt / cell);
    ++r.ticks;
    t += dt;
    if (s.enters(p_F, next_F)) {
      r.end = GridEnd::Wall;
      if (o.keep_path) r.path_F.push_back(next_F);
      break;
    }
    r.length += (next_F - p_F).norm();
    p_F = next_F;
    agent.p_W = Vec3(p_F.x() * cell, p_F.y() * cell, kZ);
    agent.v_W = Vec3(v.x(), v.y(), 0.0);
    if (o.keep_path) r.path_F.push_back(p_F);
    const double g = geodesic_at(p_F);
    r.best_remaining = std::min(r.best_remaining, g);
    if (g <= best - 1.0) {
      best = g;
      t_best = t;
      length_at_best = r.length;
    }
  }
  r.time = t;
  r.end_F = p_F;
  return r;
}

}  // namespace cmasim::planner::verify
