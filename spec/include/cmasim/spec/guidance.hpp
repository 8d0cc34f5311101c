#pragma once
// The geodesic guidance of a world's drones (planner/guidance.hpp), derived once from the
// WorldSpec: the arena and every obstacle of mass 0 at its initial pose are the static geometry;
// each drone whose community flies `cma` with `guidance: geodesic` gets the navigation field
// toward its community's goal, grown by its model's bounding radius plus the planner's
// guidance_margin (its formation offset it flies straight, once its own goal is in sight).
// Drones with the same goal and the same grid share one field. A world without static obstacles
// needs none: its free space is a box, where every geodesic is the straight line.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

struct WorldGuidance {
  planner::GuidanceSet set;
  std::vector<const planner::NavigationField*> drone_field;  // per drone, or nullptr
};

struct GuidanceIssue {
  int drone = 0;  // index into WorldSpec::drones
  planner::GuidanceProblemKind kind = planner::GuidanceProblemKind::TooLarge;
  std::string message;
};

// True if some drone of the world flies with geodesic guidance.
bool wants_guidance(const WorldSpec& world);

// Builds the fields; a drone with an issue gets none. Never throws for bad geometry.
std::shared_ptr<const WorldGuidance> derive_guidance(
    const WorldSpec& world, std::vector<GuidanceIssue>* issues,
    std::int64_t max_search_cells = planner::kMaxGuidanceSearchCells);

// Reports the issues as errors at the community's goal (or planner, for a grid too large), one
// per community and kind, naming the first drone and how many share the problem.
void report_guidance_issues(const WorldSpec& world, const std::vector<GuidanceIssue>& issues,
                            Diagnostics& diag);

}  // namespace cmasim
