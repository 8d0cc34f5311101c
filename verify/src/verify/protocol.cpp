#include "cmasim/planner/verify/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/verify/methods.hpp"

namespace cmasim::planner::verify {
namespace {

constexpr int kMaxAttempts = 1000;

// Half size of an obstacle's CMA field region, grown by the clearance, plus a cell of slack.
double keep_out(const Square& s, const ProtocolOptions& o, const PlannerConfig& cma) {
  return s.half * std::max(1.0, cma.field_weight) + o.clearance + o.cell;
}

bool covers(const Square& s, double reach, const Vec2& p) {
  return std::abs(p.x() - s.center_F.x()) < reach && std::abs(p.y() - s.center_F.y()) < reach;
}

// Snaps a point to the centre of the grid cell containing it.
Vec2 snap(const Vec2& p, const ProtocolOptions& o) {
  const double c = o.cell;
  const double x = std::clamp(std::floor(p.x() / c), 0.0, o.field_width / c - 1.0);
  const double y = std::clamp(std::floor(p.y() / c), 0.0, o.field_height / c - 1.0);
  return Vec2((x + 0.5) * c, (y + 0.5) * c);
}

Vec2 crossing_point(const ProtocolOptions& o, bool goal, double dy) {
  const double x = goal ? o.field_width - o.margin : o.margin;
  return snap(Vec2(x, 0.5 * o.field_height + dy), o);
}

}  // namespace

Rng::Rng(std::uint64_t seed, std::initializer_list<std::uint64_t> salt) : state_(seed) {
  for (const std::uint64_t s : salt) {
    state_ ^= s + 0x9e3779b97f4a7c15ULL + (state_ << 6) + (state_ >> 2);
    next();
  }
}

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::string check_options(const ProtocolOptions& o) {
  if (!(o.field_width > 0 && o.field_height > 0)) return "field size must be positive";
  if (!(o.cell > 0)) return "cell must be positive";
  const double nx = o.field_width / o.cell, ny = o.field_height / o.cell;
  if (std::abs(nx - std::round(nx)) > 1e-9 || std::abs(ny - std::round(ny)) > 1e-9)
    return "field size must be a whole number of cells";
  if (nx * ny > 16e6) return "grid larger than 16 million cells";
  if (o.min_obstacles < 0 || o.max_obstacles < o.min_obstacles || o.max_obstacles > 200)
    return "obstacle counts must satisfy 0 <= min <= max <= 200";
  if (o.placements < 1 || o.placements > 1000 || o.trials < 1 || o.trials > 1000)
    return "placements and trials must be in 1..1000";
  if (!(o.size_min > 0) || o.size_max < o.size_min ||
      o.size_max > 0.5 * std::min(o.field_width, o.field_height))
    return "obstacle sizes must satisfy 0 < min <= max <= half the field";
  if (!(o.clearance >= 0) || o.clearance > 0.25 * std::min(o.field_width, o.field_height))
    return "clearance must be in 0..a quarter of the field";
  if (o.arc_segments < 1 || o.arc_segments > 64) return "arc segments must be in 1..64";
  if (!(o.cma_rate >= 0) || o.cma_rate > 10000) return "CMA rate must be in 0..10000 Hz";
  if (!(o.tolerance > 0) || !(o.time_factor >= 1))
    return "tolerance must be positive, time factor >= 1";
  if (o.margin < 0 || 2 * o.margin >= o.field_width) return "margin must fit the field";
  if (o.jitter < 0 || o.jitter > 0.25 * o.field_height) return "jitter must be in 0..H/4";
  return {};
}

std::vector<Instance> generate_instances(const ProtocolOptions& o, const PlannerConfig& cma) {
  std::vector<Instance> out;
  for (int n = o.min_obstacles; n <= o.max_obstacles; ++n) {
    for (int p = 0; p < o.placements; ++p) {
      std::vector<Instance> trials;
      for (int attempt = 0; attempt < kMaxAttempts && trials.empty(); ++attempt) {
        Rng rng(o.seed, {1, static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(p),
                         static_cast<std::uint64_t>(attempt)});
        std::vector<Square> squares;
        for (int k = 0; k < n; ++k) {
          const double side = o.size_min + (o.size_max - o.size_min) * rng.uniform();
          const double h = 0.5 * side;
          squares.push_back(
              {Vec2(rng.uniform(h, o.field_width - h), rng.uniform(h, o.field_height - h)), h});
        }
        bool ok = true;
        for (int t = 0; t < o.trials && ok; ++t) {
          Instance inst{n, p, t, squares, Vec2::Zero(), Vec2::Zero()};
          bool placed = false;
          for (int draw = 0; draw < kMaxAttempts && !placed; ++draw) {
            Rng pair(o.seed, {2, static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(p),
                              static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(draw)});
            if (o.pairs == PairMode::Crossing) {
              // Trial 0 is the nominal crossing; later trials shift the whole crossing line up
              // or down (it stays horizontal, so an empty field stays a straight A* line).
              const double dy = t == 0 ? 0.0 : pair.uniform(-o.jitter, o.jitter);
              inst.start_F = crossing_point(o, false, dy);
              inst.goal_F = crossing_point(o, true, dy);
            } else {
              inst.start_F =
                  snap(Vec2(pair.uniform(0, o.field_width), pair.uniform(0, o.field_height)), o);
              inst.goal_F =
                  snap(Vec2(pair.uniform(0, o.field_width), pair.uniform(0, o.field_height)), o);
              if ((inst.goal_F - inst.start_F).norm() < o.min_pair_distance) continue;
            }
            placed = std::none_of(squares.begin(), squares.end(), [&](const Square& s) {
              const double reach = keep_out(s, o, cma);
              return covers(s, reach, inst.start_F) || covers(s, reach, inst.goal_F);
            });
            // The crossing's trial 0 has nothing to redraw: redraw the placement instead.
            if (o.pairs == PairMode::Crossing && t == 0) break;
          }
          if (placed) {
            const grid2d::OccupancyGrid grid = instance_grid(inst, o);
            const grid2d::Cell a = grid.cell_of(inst.start_F), b = grid.cell_of(inst.goal_F);
            placed = grid2d::astar(grid, a, b).found;
          }
          if (placed) {
            trials.push_back(std::move(inst));
          } else {
            ok = false;
          }
        }
        if (!ok) trials.clear();
      }
      for (Instance& inst : trials) out.push_back(std::move(inst));
    }
  }
  return out;
}

Instance figure4_instance(const ProtocolOptions& o, double side) {
  Instance inst;
  inst.obstacles = 1;
  inst.start_F = crossing_point(o, false, 0.0);
  inst.goal_F = crossing_point(o, true, 0.0);
  const Vec2 mid = 0.5 * (inst.start_F + inst.goal_F);
  inst.squares.push_back({mid + Vec2(0.0, 1.0), 0.5 * side});
  return inst;
}

}  // namespace cmasim::planner::verify
