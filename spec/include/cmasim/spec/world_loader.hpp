#pragma once
// Loading world files into an immutable WorldSpec. Every problem found is reported through
// Diagnostics with file:line:col, all of them in one pass; the result is null if any error.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

struct LoadOptions {
  std::optional<std::uint64_t> seed;  // overrides `seed:` (random blocks are placed with it)
  std::optional<double> duration;     // overrides `duration:` [s]
  // The guidance fields of the world may search at most this many cells together (a world past
  // it is an error); a caller on a time budget (the fuzz target) lowers it.
  std::int64_t max_guidance_search_cells = planner::kMaxGuidanceSearchCells;
};

// Loads a world file. Relative paths inside it resolve against the file's directory.
std::unique_ptr<const WorldSpec> load_world_file(const std::string& path,
                                                 const LoadOptions& options, Diagnostics& diag);

// Loads a world from text; `display_name` is used in diagnostics, `base_dir` for relative paths.
std::unique_ptr<const WorldSpec> load_world_text(std::string_view yaml,
                                                 const std::string& display_name,
                                                 const std::string& base_dir,
                                                 const LoadOptions& options, Diagnostics& diag);

// The embedded default world: the seed paper's 3D room, 5 drones corner to corner through 20
// bouncing obstacles.
std::string_view default_world_text();
inline constexpr const char* kDefaultWorldName = "<embedded>/default.yaml";

// The directory relative paths of the default world resolve against (the project root).
std::string default_world_base_dir();
// Loads default_world_text() as kDefaultWorldName with default_world_base_dir().
std::unique_ptr<const WorldSpec> load_default_world(const LoadOptions& options, Diagnostics& diag);

}  // namespace cmasim
