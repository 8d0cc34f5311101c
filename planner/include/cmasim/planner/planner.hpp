#pragma once
// The interface every planner implements, and the factory that builds one from its config.
#include <memory>
#include <span>
#include <string_view>

#include "cmasim/planner/config.hpp"
#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

class NavigationField;

class Planner {
 public:
  virtual ~Planner() = default;

  // Computes one output per task member from `snapshot`. `dt` is the planner period [s].
  // Allocates nothing once constructed: per-member state is sized by the constructor.
  virtual void plan(const Snapshot& snapshot, const CommunityTask& task, double dt,
                    std::span<PlanOutput> out) = 0;

  virtual std::string_view name() const = 0;

  // Sizes every per-tick buffer for snapshots of up to `agents` agents and `obstacles`
  // obstacles in `arena`, so that plan() allocates nothing from its first call on. Optional:
  // without it the first plan() sizes the buffers.
  virtual void prepare(const ArenaBounds& /*arena*/, std::size_t /*agents*/,
                       std::size_t /*obstacles*/) {}

  // Global guidance, one field per task member (in task.members order), or nullptr where a
  // member has none. The fields are built before the run and outlive the planner's use of them.
  // Planners without guidance ignore it.
  virtual void set_guidance(std::span<const NavigationField* const> /*fields*/) {}
};

// Builds the planner `config.type` names, for a community of `member_count` vehicles.
// The config must have passed validate_planner_config(); misconfiguration is a programming error.
std::unique_ptr<Planner> make_planner(const PlannerConfig& config, int member_count);

}  // namespace cmasim::planner
