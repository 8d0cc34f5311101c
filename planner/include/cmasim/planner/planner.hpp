#pragma once
// The interface every planner implements, and the factory that builds one from its config.
#include <memory>
#include <span>
#include <string_view>

#include "cmasim/planner/config.hpp"
#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

class Planner {
 public:
  virtual ~Planner() = default;

  // Computes one output per task member from `snapshot`. `dt` is the planner period [s].
  // Allocates nothing once constructed: per-member state is sized by the constructor.
  virtual void plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
                    std::span<PlanOutput> out) = 0;

  virtual std::string_view name() const = 0;
};

// Builds the planner `config.type` names, for a community of `member_count` vehicles.
// The config must have passed validate_planner_config(); misconfiguration is a programming error.
std::unique_ptr<Planner> make_planner(const PlannerConfig& config, int member_count);

}  // namespace cmasim::planner
