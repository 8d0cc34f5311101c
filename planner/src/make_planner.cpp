#include <stdexcept>

#include "cmasim/planner/planner.hpp"
#include "cmasim/planner/straight_planner.hpp"

namespace cmasim::planner {

std::unique_ptr<Planner> make_planner(const PlannerConfig& config, int member_count) {
  switch (config.type) {
    case PlannerType::Straight:
      return std::make_unique<StraightPlanner>(config);
    case PlannerType::Cma:
    case PlannerType::CmaPaper:
    case PlannerType::AStarIntervals:
      break;
  }
  throw std::logic_error("planner type not built into this binary: " +
                         std::string(to_string(config.type)));
}

}  // namespace cmasim::planner
