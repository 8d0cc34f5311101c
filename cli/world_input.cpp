#include "world_input.hpp"

#include <filesystem>
#include <iostream>

namespace cmasim::cli {

std::unique_ptr<const WorldSpec> load_world_for_cli(const std::string& path,
                                                    const LoadOptions& options) {
  Diagnostics diag;
  std::unique_ptr<const WorldSpec> spec;
  if (path.empty()) {
    spec = load_world_text(default_world_text(), kDefaultWorldName,
                           std::filesystem::path(CMASIM_SOURCE_ROOT).string(), options, diag);
  } else {
    spec = load_world_file(path, options, diag);
  }
  diag.print(std::cerr);
  if (diag.has_errors()) spec.reset();
  return spec;
}

}  // namespace cmasim::cli
