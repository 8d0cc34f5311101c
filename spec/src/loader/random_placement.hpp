#pragma once
// Expansion of `random:` obstacle blocks: seeded, without overlaps (bounding spheres) with each
// other, the fixed obstacles, the drones' starts, or the walls.
#include <cstdint>
#include <string>
#include <vector>

#include "loader/obstacle_reader.hpp"
#include "loader/sphere_grid.hpp"

namespace cmasim::loader {

// Tries per obstacle before a block is declared unplaceable.
inline constexpr int kPlacementAttempts = 1000;
// Bound on the overlap tests (SphereGrid::work) of all random blocks of a world together, so an
// adversarial world fails in about a second instead of running for hours. Legitimate worlds of
// 1e5 obstacles need a few million.
inline constexpr std::uint64_t kMaxPlacementWork = 100'000'000;

// Largest bounding radius an obstacle of the block can have [m].
double max_bounding_radius(const RandomBlock& block);

// Appends block.count obstacles to `out` and adds them to `occupied`. The generator stream is
// fixed by (world_seed, block_ordinal, block.seed_offset), so one block's draws do not depend
// on any other block. Returns an empty string, or why the block cannot be placed.
std::string place_random_block(const RandomBlock& block, int block_ordinal,
                               std::uint64_t world_seed, const ArenaSpec& arena,
                               SphereGrid& occupied, std::vector<ObstacleSpec>& out);

}  // namespace cmasim::loader
