#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <tuple>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/planner/obstacle_geometry.hpp"

namespace cmasim::planner {
namespace {

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g m", v);
  return buf;
}

}  // namespace

std::vector<GuidanceProblem> GuidanceSet::build(const ArenaBounds& arena,
                                                std::span<const ObstacleState> static_obstacles,
                                                std::span<const GuidanceRequest> requests,
                                                std::int64_t max_bytes,
                                                std::int64_t max_search_cells) {
  grids_.clear();
  fields_.clear();
  request_field_.assign(requests.size(), -1);
  std::vector<GuidanceProblem> problems;
  // Requests that share a grid and a goal share a field: the keys compare exactly, as the same
  // world always produces the same numbers.
  struct GridKey {
    double cell, inflate, radius;
    bool planar, arena_walls;
  };
  std::vector<GridKey> grid_keys;
  std::map<std::tuple<int, double, double, double>, int> field_of;  // (grid, goal) -> field
  std::int64_t bytes = 0, searched = 0;
  for (std::size_t k = 0; k < requests.size(); ++k) {
    const GuidanceRequest& r = requests[k];
    int gi = -1;
    for (std::size_t j = 0; j < grid_keys.size(); ++j)
      if (grid_keys[j].cell == r.cell && grid_keys[j].inflate == r.inflate &&
          grid_keys[j].radius == r.radius && grid_keys[j].planar == r.planar &&
          grid_keys[j].arena_walls == r.arena_walls)
        gi = static_cast<int>(j);
    if (gi < 0) {
      auto grid = std::make_unique<GuidanceGrid>();
      const std::string err = grid->build(arena, static_obstacles, r.cell, r.inflate, r.radius,
                                          r.planar, r.arena_walls);
      if (!err.empty()) {
        problems.push_back({k, GuidanceProblemKind::TooLarge, err});
        continue;
      }
      gi = static_cast<int>(grids_.size());
      grids_.push_back(std::move(grid));
      grid_keys.push_back({r.cell, r.inflate, r.radius, r.planar, r.arena_walls});
    }
    const GuidanceGrid& grid = *grids_[static_cast<std::size_t>(gi)];
    const auto key = std::make_tuple(gi, r.goal_W.x(), r.goal_W.y(), r.goal_W.z());
    const auto found = field_of.find(key);
    int fi = found == field_of.end() ? -1 : found->second;
    if (fi < 0) {
      const std::int64_t need = grid.size() * kGuidanceFieldBytesPerCell;
      if (searched + grid.size() > max_search_cells) {
        problems.push_back({k, GuidanceProblemKind::TooLarge,
                            "the guidance fields would search more than " +
                                std::to_string(max_search_cells) + " cells together (" +
                                std::to_string(fields_.size() + 1) + " distinct goals x " +
                                std::to_string(grid.size()) +
                                " cells); use a larger guidance_cell or fewer distinct goals"});
        continue;
      }
      if (bytes + need > max_bytes) {
        problems.push_back({k, GuidanceProblemKind::TooLarge,
                            "the guidance fields would need more than " +
                                std::to_string(max_bytes >> 20) + " MiB (" +
                                std::to_string(fields_.size() + 1) + " distinct goals x " +
                                std::to_string(grid.size()) +
                                " cells); use a larger guidance_cell or fewer "
                                "distinct goals (formation: none shares one goal)"});
        continue;
      }
      auto field = std::make_unique<NavigationField>();
      // The goal itself is checked exactly: a vehicle there would touch a static surface.
      double clear = std::numeric_limits<double>::infinity();
      for (int k = 0; r.arena_walls && k < (r.planar ? 2 : 3); ++k)
        clear = std::min({clear, r.goal_W[k] - arena.min_W[k], arena.max_W[k] - r.goal_W[k]});
      for (const ObstacleState& o : static_obstacles)
        clear = std::min(clear, distance_to_shape(o, r.goal_W, 1.0, r.planar));
      const FieldStatus status =
          clear < r.radius ? FieldStatus::GoalBlocked : field->reset(&grid, r.goal_W);
      if (status != FieldStatus::Ready) {
        problems.push_back({k,
                            status == FieldStatus::GoalBlocked ? GuidanceProblemKind::GoalBlocked
                                                               : GuidanceProblemKind::GoalOutside,
                            status == FieldStatus::GoalBlocked
                                ? "the goal lies closer than the drone's bounding radius " +
                                      metres(r.radius) +
                                      " to a wall or a static obstacle: a drone there would "
                                      "touch it"
                                : "the goal lies outside the arena"});
        continue;
      }
      field->settle_all();
      bytes += need;
      searched += grid.size();
      fi = static_cast<int>(fields_.size());
      fields_.push_back(std::move(field));
      field_of.emplace(key, fi);
    }
    const NavigationField& f = *fields_[static_cast<std::size_t>(fi)];
    if (!std::isfinite(f.distance_at(r.start_W))) {
      problems.push_back(
          {k, GuidanceProblemKind::Unreachable,
           "the goal cannot be reached from the start through the static geometry: every way "
           "passes closer than the drone's bounding radius " +
               metres(r.radius) + " to a wall or a static obstacle (on the guidance grid of " +
               metres(r.cell) + " cells)"});
      continue;
    }
    request_field_[k] = fi;
  }
  return problems;
}

const NavigationField* GuidanceSet::field(std::size_t request) const {
  if (request >= request_field_.size() || request_field_[request] < 0) return nullptr;
  return fields_[static_cast<std::size_t>(request_field_[request])].get();
}

std::int64_t GuidanceSet::bytes() const {
  std::int64_t b = 0;
  for (const auto& g : grids_) b += g->size();
  for (const auto& f : fields_) b += f->grid().size() * kGuidanceFieldBytesPerCell;
  return b;
}

}  // namespace cmasim::planner
