#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

std::string_view planner_name(const CommunitySpec& community) {
  return community.external_planner ? std::string_view("external")
                                    : planner::to_string(community.planner.type);
}

}  // namespace cmasim
