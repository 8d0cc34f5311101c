#pragma once
// CMA flown kinematically (p += v dt, one vehicle) through a Moving AI grid map.
//
// How the map is presented to the planner: every blocked cell is a unit Box obstacle (planar,
// bounding radius that of its square), one cell = `cell_m` metres (default 1 m, so that the
// planner's SI geometry fits a one-cell corridor: the 0.5 m allowance and boundary-following
// stand-off are half a cell). Each tick the planner sees only the blocked cells whose field can
// reach the vehicle (a window of cells around it, always a superset of what the planner's own
// spatial hash would return from the whole map), so a tick costs the same on any map size.
//
// The run ends, with its reason, as soon as the outcome is decided:
//   arrived     within the tolerance of the goal;
//   wall        the straight move of one tick met the open interior of a blocked cell (or of the
//               map's outside), or passed through the zero-width gap where two blocked cells
//               touch at a corner (which the octile benchmark forbids). The run stops there;
//   stuck       no progress for a whole window and the vehicle barely moved: a local minimum
//               where it stopped;
//   oscillating no progress for a whole window while it kept moving: a limit cycle, or boundary
//               following that leads nowhere;
//   timeout     the time budget ran out while it still made progress.
// Progress is measured along the map, not through walls: the geodesic (any-angle) distance to
// the goal of the vehicle's cell, from the scenario's navigation field (planner/guidance.hpp),
// the same field that guides `cma` (guidance: geodesic). The field is a search out of the goal
// focused on the start, settled only as far as the flight reaches, so a scenario costs what its
// corridor covers, not the map's area. A window without progress is `no_progress_s` of
// simulated time in which the best geodesic distance reached did not shrink by one cell.
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "cmasim/planner/config.hpp"
#include "cmasim/planner/grid2d/movingai.hpp"
#include "cmasim/planner/verify/protocol.hpp"

namespace cmasim::planner::verify {

enum class GridEnd : std::uint8_t { Arrived, Wall, Stuck, Oscillating, Timeout };
inline constexpr int kGridEndCount = 5;
std::string_view to_string(GridEnd end);

struct GridCmaOptions {
  double cell_m = 1.0;           // metres per map cell
  double tolerance_cells = 0.5;  // arrival radius [cells], never below one step
  double time_factor = 8.0;      // budget: this many times the optimal length at vmax, + 10 s
  double no_progress_s = 20.0;   // window without geodesic progress that ends a run [s]
  double stuck_cells = 1.0;      // "stuck" if the vehicle moved less than this in the window
  bool keep_path = false;
};

struct GridCmaResult {
  GridEnd end = GridEnd::Timeout;
  bool reached = false;
  double length = 0.0;  // flown [cells], plus the last leg to the goal when arrived
  double time = 0.0;    // simulated [s]
  int ticks = 0;
  int stall_ticks = 0;          // ticks the planner reported Stalled or Escaping
  double best_remaining = 0.0;  // smallest geodesic distance to the goal reached [cells]
  grid2d::Vec2 end_F = grid2d::Vec2::Zero();  // last position [cells]
  std::vector<grid2d::Vec2> path_F;           // [cells], if keep_path
};

// Reusable across the scenarios of one map: allocates its buffers once.
class GridCmaRunner {
 public:
  GridCmaRunner(const grid2d::MovingAiMap& map, const PlannerConfig& config,
                const GridCmaOptions& options);
  ~GridCmaRunner();
  GridCmaRunner(const GridCmaRunner&) = delete;
  GridCmaRunner& operator=(const GridCmaRunner&) = delete;

  GridCmaResult run(const grid2d::Cell& start, const grid2d::Cell& goal);

  // True if the straight move a -> b [cells] meets a blocked cell's open interior, the outside
  // of the map, or a corner gap between two diagonally touching blocked cells.
  bool move_enters_wall(const grid2d::Vec2& a_F, const grid2d::Vec2& b_F) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cmasim::planner::verify
