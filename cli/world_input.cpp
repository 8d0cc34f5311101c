#include "world_input.hpp"

#include <iostream>

namespace cmasim::cli {

std::unique_ptr<const WorldSpec> load_world_for_cli(const std::string& path,
                                                    const LoadOptions& options) {
  Diagnostics diag;
  std::unique_ptr<const WorldSpec> spec;
  if (path.empty()) {
    spec = load_default_world(options, diag);
  } else {
    spec = load_world_file(path, options, diag);
  }
  diag.print(std::cerr);
  if (diag.has_errors()) spec.reset();
  return spec;
}

}  // namespace cmasim::cli
