#pragma once
// Loading the world a command names (or the embedded default), printing diagnostics.
#include <memory>
#include <optional>
#include <string>

#include "cmasim/spec/world_loader.hpp"

namespace cmasim::cli {

// Loads `path` (empty: the embedded default world). Prints every diagnostic to stderr.
// Returns null if there was any error.
std::unique_ptr<const WorldSpec> load_world_for_cli(const std::string& path,
                                                    const LoadOptions& options);

}  // namespace cmasim::cli
