#pragma once
// Loading the world a command names (or the embedded default), printing diagnostics.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cmasim/spec/world_loader.hpp"

namespace cmasim::cli {

// What the command does with the world: only running it needs every planner to be built in.
enum class WorldUse : std::uint8_t { Run, Check };

// Loads `path` (empty: the embedded default world). Prints every diagnostic to stderr.
// Returns null if there was any error. For WorldUse::Run, a community with an external planner
// (its setpoints come from Python) is an error at its planner block.
std::unique_ptr<const WorldSpec> load_world_for_cli(const std::string& path,
                                                    const LoadOptions& options,
                                                    WorldUse use = WorldUse::Run);

}  // namespace cmasim::cli
