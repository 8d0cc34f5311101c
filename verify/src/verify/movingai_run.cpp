#include "cmasim/planner/verify/movingai_run.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/verify/statistics.hpp"

namespace cmasim::planner::verify {

std::vector<MovingAiOutcome> run_movingai(const grid2d::MovingAiMap& map,
                                          const std::vector<grid2d::MovingAiScenario>& scenarios,
                                          const ProtocolOptions& options,
                                          const MovingAiRunOptions& run) {
  grid2d::GridSearcher prototype(map.to_grid());
  prototype.build_landmarks(kMovingAiLandmarks);
  const PlannerConfig config = cma_config(run.cma_method, options);
  const int total = static_cast<int>(scenarios.size());
  std::vector<MovingAiOutcome> out(scenarios.size());
  // Scenarios are independent: each worker has its own searcher and CMA runner (a field of
  // 13 bytes a cell), takes the next scenario, and writes its outcome in the scenario's place.
  // Every outcome is what one worker alone would compute, whatever the count.
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int done = 0;
  const auto work = [&] {
    grid2d::GridSearcher searcher = prototype;
    std::unique_ptr<GridCmaRunner> cma;
    if (run.with_cma) cma = std::make_unique<GridCmaRunner>(map, config, run.grid);
    for (int i = next++; i < total; i = next++) {
      const grid2d::MovingAiScenario& s = scenarios[static_cast<std::size_t>(i)];
      MovingAiOutcome& o = out[static_cast<std::size_t>(i)];
      o.line = s.line;
      o.optimal = s.optimal;
      o.tolerance = grid2d::published_tolerance(s);
      o.astar.method = Method::AStar;
      o.astar.reached = searcher.astar(s.start, s.goal);
      o.astar.length = searcher.length();
      o.astar_matches = o.astar.reached && std::abs(o.astar.length - s.optimal) <= o.tolerance;
      o.theta.method = Method::ThetaStar;
      o.theta.reached = searcher.theta_star(s.start, s.goal);
      o.theta.length = searcher.length();
      if (cma) {
        o.with_cma = true;
        o.cma_method = run.cma_method;
        o.cma = cma->run(s.start, s.goal);
      }
      if (run.progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        run.progress(++done, total);
      }
    }
  };
  const int jobs = std::clamp(run.jobs, 1, std::max(1, total));
  std::vector<std::thread> workers;
  workers.reserve(static_cast<std::size_t>(jobs - 1));
  for (int j = 1; j < jobs; ++j) workers.emplace_back(work);
  work();
  for (std::thread& t : workers) t.join();
  return out;
}

MovingAiSummary summarize_movingai(const std::vector<MovingAiOutcome>& outcomes) {
  MovingAiSummary s;
  for (const MovingAiOutcome& o : outcomes) {
    ++s.scenarios;
    if (o.astar_matches) ++s.astar_matches;
    s.max_tolerance = std::max(s.max_tolerance, o.tolerance);
    if (o.astar.reached)
      s.astar_max_error = std::max(s.astar_max_error, std::abs(o.astar.length - o.optimal));
    if (o.theta.reached) {
      ++s.theta_reached;
      if (o.optimal > 0) s.theta_ratio.add(o.theta.length / o.optimal);
    }
    if (o.with_cma) {
      ++s.cma_runs;
      ++s.cma_ends[static_cast<std::size_t>(o.cma.end)];
      s.cma_ticks += o.cma.ticks;
      if (o.cma.reached) {
        ++s.cma_reached;
        if (o.optimal > 0) s.cma_ratio.add(o.cma.length / o.optimal);
      }
    }
  }
  s.theta_ratio.finish();
  s.cma_ratio.finish();
  return s;
}

}  // namespace cmasim::planner::verify
