#pragma once
// Solves Moving AI scenarios with A* (checked against the file's optimal length), Theta* and CMA
// (flown kinematically through the map, see grid_cma.hpp). Map row y is field y; lengths are in
// cells.
#include <array>
#include <functional>
#include <vector>

#include "cmasim/planner/grid2d/movingai.hpp"
#include "cmasim/planner/verify/grid_cma.hpp"
#include "cmasim/planner/verify/methods.hpp"
#include "cmasim/planner/verify/statistics.hpp"

namespace cmasim::planner::verify {

// Landmarks for Theta*'s heuristic (GridSearcher::build_landmarks), built once per map.
constexpr int kMovingAiLandmarks = 4;

struct MovingAiOutcome {
  int line = 0;            // in the .scen file
  double optimal = 0.0;    // as published
  double tolerance = 0.0;  // A* matches when |A* - optimal| <= this (published_tolerance)
  MethodResult astar, theta;
  bool astar_matches = false;
  bool with_cma = false;
  Method cma_method = Method::Cma;
  GridCmaResult cma;
};

struct MovingAiSummary {
  int scenarios = 0;
  int astar_matches = 0;
  double astar_max_error = 0.0;
  double max_tolerance = 0.0;  // the largest tolerance any scenario was given
  int theta_reached = 0;
  Range theta_ratio;  // L / optimal
  int cma_runs = 0;
  int cma_reached = 0;
  std::array<int, kGridEndCount> cma_ends{};  // runs per GridEnd
  Range cma_ratio;                            // L / optimal, over arrived runs
  long cma_ticks = 0;
};

struct MovingAiRunOptions {
  bool with_cma = true;
  Method cma_method = Method::Cma;  // Cma or CmaPaper
  GridCmaOptions grid;
  // Scenarios run at once, each on its own thread (at least 1); the outcomes are the same for
  // any count.
  int jobs = 1;
  // Called after each scenario with (done, total), one call at a time; may be empty.
  std::function<void(int, int)> progress;
};

std::vector<MovingAiOutcome> run_movingai(const grid2d::MovingAiMap& map,
                                          const std::vector<grid2d::MovingAiScenario>& scenarios,
                                          const ProtocolOptions& options,
                                          const MovingAiRunOptions& run);

MovingAiSummary summarize_movingai(const std::vector<MovingAiOutcome>& outcomes);

}  // namespace cmasim::planner::verify
