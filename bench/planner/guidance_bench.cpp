// guidance_bench: what one navigation field costs to build (planner/guidance.hpp), once per goal
// before a run: a 30 x 20 x 5 m hall of three full-height shelves (the serpentine warehouse of
// issue 24) at the default 0.25 m cell, and a 512 x 512 maze map at 1 m per cell (verify --map),
// whole (every reachable cell) and focused on one start (what verify --map settles). Release.
#include <benchmark/benchmark.h>

#include <vector>

#include "cmasim/planner/grid2d/map_generators.hpp"
#include "cmasim/planner/guidance.hpp"

namespace {

using cmasim::planner::ArenaBounds;
using cmasim::planner::GuidanceGrid;
using cmasim::planner::NavigationField;
using cmasim::planner::ObstacleShape;
using cmasim::planner::ObstacleState;
using cmasim::planner::Vec3;

ObstacleState shelf(double x, double y) {
  ObstacleState o;
  o.shape = ObstacleShape::Box;
  o.p_W = Vec3(x, y, 2.5);
  o.half_extents_O = Vec3(0.5, 8.0, 2.5);
  o.bounding_radius = o.half_extents_O.norm();
  o.fixed = true;
  return o;
}

void BM_GuidanceHall30x20x5(benchmark::State& state) {
  const std::vector<ObstacleState> shelves = {shelf(7.5, 8), shelf(15, 12), shelf(22.5, 8)};
  GuidanceGrid grid;
  const double radius = 0.0613;  // crazyflie2's bounding sphere
  grid.build(ArenaBounds{Vec3::Zero(), Vec3(30, 20, 5)}, shelves, 0.25, radius + 0.3, radius,
             false);
  NavigationField field;
  for (auto _ : state) {
    field.reset(&grid, Vec3(27, 17, 1.5));
    field.settle_all();
    benchmark::DoNotOptimize(field.distance_at(Vec3(2, 2, 1.5)));
  }
  state.counters["cells"] = static_cast<double>(grid.size());
  state.counters["settled"] = static_cast<double>(field.settled_count());
  state.SetLabel("one field: Lazy Theta*, every reachable cell");
}

// The free cell nearest the corner (x, y) of the grid, as a point [m].
Vec3 free_near(const GuidanceGrid& grid, int x, int y) {
  for (int r = 0;; ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (grid.inside(x + dx, y + dy, 0) && !grid.blocked(x + dx, y + dy, 0))
          return grid.centre_W(grid.index(x + dx, y + dy, 0));
}

GuidanceGrid maze_grid() {
  namespace g2 = cmasim::planner::grid2d;
  const g2::MovingAiMap map = g2::generate_maze(512, 512, 32, 9);
  GuidanceGrid grid;
  grid.reset(Vec3::Zero(), 1.0, map.width, map.height, 1, true);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (map.is_blocked(x, y)) grid.set_blocked(x, y, 0, true);
  return grid;
}

void BM_GuidanceMaze512_Whole(benchmark::State& state) {
  const GuidanceGrid grid = maze_grid();
  const Vec3 start = free_near(grid, 0, 0), goal = free_near(grid, 511, 511);
  NavigationField field;
  for (auto _ : state) {
    field.reset(&grid, goal);
    field.settle_all();
    benchmark::DoNotOptimize(field.distance_at(start));
  }
  state.counters["cells"] = static_cast<double>(grid.size());
  state.counters["settled"] = static_cast<double>(field.settled_count());
  state.SetLabel("corner to corner, every reachable cell");
}

void BM_GuidanceMaze512_Focused(benchmark::State& state) {
  const GuidanceGrid grid = maze_grid();
  const Vec3 start = free_near(grid, 0, 0), goal = free_near(grid, 511, 511);
  NavigationField field;
  for (auto _ : state) {
    field.reset(&grid, goal);
    field.focus_on(start);
    field.settle(grid.cell_of(start));
    benchmark::DoNotOptimize(field.distance_at(start));
  }
  state.counters["settled"] = static_cast<double>(field.settled_count());
  state.SetLabel("corner to corner, settled up to the start");
}

BENCHMARK(BM_GuidanceHall30x20x5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GuidanceMaze512_Whole)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GuidanceMaze512_Focused)->Unit(benchmark::kMillisecond);

}  // namespace
