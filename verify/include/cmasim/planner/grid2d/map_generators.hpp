#pragma once
// Seeded generators of grid maps of the kinds in the Moving AI benchmark sets (Sturtevant 2012),
// for tests and benchmarks: the real files are not available offline. Every generator is
// deterministic in its seed (SplitMix64, no standard library distributions).
//   maze:   a perfect maze (randomized depth-first search) with corridors `corridor` cells wide
//           and walls one cell thick, like maze512-32-*;
//   random: every cell blocked independently with probability `density`, like random512-33-*;
//   rooms:  square rooms of `room` free cells separated by one-cell walls, each wall between two
//           rooms opened by a doorway of `door` cells at a random place with probability
//           `open_probability` (always for the walls of a spanning tree, so every room is
//           reachable), like room*-*-*.
// Scenarios are drawn between random free cells of one connected component, in the published
// format (bucket = floor(optimal / 4)); their optimal length is filled in by the caller's solver.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "cmasim/planner/grid2d/movingai.hpp"

namespace cmasim::planner::grid2d {

MovingAiMap generate_maze(int width, int height, int corridor, std::uint64_t seed);
MovingAiMap generate_random(int width, int height, double density, std::uint64_t seed);
MovingAiMap generate_rooms(int width, int height, int room, int door, double open_probability,
                           std::uint64_t seed);

// `count` start/goal pairs in the largest 8-connected component of free cells (corner cutting
// forbidden, as the searches), optimal set to 0; `map_name` goes into each line.
std::vector<MovingAiScenario> generate_scenarios(const MovingAiMap& map, int count,
                                                 std::string_view map_name, std::uint64_t seed);

// The length a solver of the older benchmark sets reported: the octile length of `path` (cells,
// start ... goal, 8-connected moves) accumulated in single precision move by move, with
// float(sqrt 2) per diagonal. On paths ~1300 long it reads ~0.005 above the exact length, as in
// orz103d's file.
double single_precision_length(std::span<const Cell> path);

}  // namespace cmasim::planner::grid2d
