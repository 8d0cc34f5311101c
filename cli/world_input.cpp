#include "world_input.hpp"

#include <iostream>

namespace cmasim::cli {

std::unique_ptr<const WorldSpec> load_world_for_cli(const std::string& path,
                                                    const LoadOptions& options, WorldUse use) {
  Diagnostics diag;
  std::unique_ptr<const WorldSpec> spec;
  if (path.empty()) {
    spec = load_default_world(options, diag);
  } else {
    spec = load_world_file(path, options, diag);
  }
  if (spec && use == WorldUse::Run) {
    for (const CommunitySpec& c : spec->communities) {
      if (c.external_planner && c.count > 0)
        diag.error(c.planner_loc, "community '" + c.name +
                                      "' has an external planner: its setpoints come from "
                                      "Python (import cmasim, docs/python.md), not from the "
                                      "command line");
    }
  }
  diag.print(std::cerr);
  if (diag.has_errors()) spec.reset();
  return spec;
}

}  // namespace cmasim::cli
