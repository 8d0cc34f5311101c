#pragma once
// `communities:`: read each community, resolve its model and planner, check its spawns, and
// expand its members into WorldSpec::drones.
#include "loader/yaml.hpp"

#include <cstdint>
#include <vector>

#include "cmasim/spec/world_spec.hpp"
#include "loader/model_loader.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

// Room kept between a random obstacle and a drone's start, beyond the drone's radius [m].
inline constexpr double kSpawnClearance = 0.25;
// Bound on the overlap tests of all spawn checks of a world (see kMaxPlacementWork).
inline constexpr std::uint64_t kMaxSpawnCheckWork = 100'000'000;

// Reads the sequence into world.communities and world.drones (world.planner, world.arena and
// world.obstacles without random blocks must already be filled in).
// Communities without their own `planner:` get the world's, located at world_planner_loc.
// Returns the node of each community read, parallel to world.communities.
std::vector<YAML::Node> read_communities(Reader& r, const YAML::Node& seq,
                                         const SourceLoc& world_planner_loc, ModelRegistry& models,
                                         WorldSpec& world);

// Checks every drone's start and goal against the arena, the fixed obstacles and the other
// communities' drones.
void check_spawns(Reader& r, const std::vector<YAML::Node>& nodes,
                  const std::vector<ObstacleSpec>& fixed, WorldSpec& world);

}  // namespace cmasim::loader
