#pragma once
// The baseline: fly straight at the goal at vmax, ramp the speed down inside the braking
// distance, and hold at the goal. It ignores obstacles and neighbours on purpose.
#include "cmasim/planner/planner.hpp"

namespace cmasim::planner {

class StraightPlanner final : public Planner {
 public:
  explicit StraightPlanner(const PlannerConfig& config) : config_(config) {}
  void plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
            std::span<PlanOutput> out) override;
  std::string_view name() const override { return "straight"; }

 private:
  PlannerConfig config_;
};

}  // namespace cmasim::planner
