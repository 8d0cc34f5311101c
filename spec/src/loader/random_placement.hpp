#pragma once
// Expansion of `random:` obstacle blocks: seeded, without overlaps (bounding spheres) with each
// other, the fixed obstacles, the drones' starts, or the walls, and never on a course that
// reaches a drone's start within kStartGraceTime (issue 24).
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
// A random obstacle flying at its drawn velocity (bouncing off the walls) must not come within
// reach of a drone's start before this time [s]: the drones get this long to react.
inline constexpr double kStartGraceTime = 2.0;
// Straight pieces of such a path followed exactly (the first piece plus its bounces); beyond
// them, the rest of the path is bounded by a sphere (a very fast obstacle in a small arena).
inline constexpr int kMaxPathPieces = 256;

// The drones' starts as random obstacles must keep clear of them: a sphere about each start of
// the drone's bounding radius plus kSpawnClearance. An obstacle is on a course to a start if its
// bounding sphere, moving from p0 at its velocity for kStartGraceTime and reflected off the
// arena's walls like the physics reflects it (restitution 1, no friction, no gravity; its shape
// is axis-aligned, so its centre reflects at half extents from each wall), overlaps one of
// them. Its path is followed piece by piece between bounces; each piece is clipped to the box
// of all starts and tested in chunks through a grid of the starts, so the cost does not grow
// with the number of drones far from the path.
class StartGuard {
 public:
  explicit StartGuard(const WorldSpec& world);
  // True if an obstacle of bounding radius `radius` and half extents `half`, at p0 with
  // velocity v, reaches a start within kStartGraceTime. A resting obstacle never does (its
  // clearance at t = 0 is the placement's overlap test).
  bool on_course(const Vec3& p0, const Vec3& v, const Vec3& half, double radius) const;
  // Pieces, chunks and grid cells and spheres visited by all queries so far.
  std::uint64_t work() const { return work_ + grid_.work(); }

 private:
  // True if the sphere of `radius` moving along the segment [a, b] overlaps a start's sphere.
  bool segment_hits(const Vec3& a, const Vec3& b, double radius) const;
  SphereGrid grid_;
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
  double max_radius_ = 0.0;
  Vec3 box_lo_, box_hi_;  // of the starts' spheres
  Vec3 arena_;
  mutable std::uint64_t work_ = 0;
};

// Largest bounding radius an obstacle of the block can have [m].
double max_bounding_radius(const RandomBlock& block);

// Appends block.count obstacles to `out` and adds them to `occupied`. The generator stream is
// fixed by (world_seed, block_ordinal, block.seed_offset), so one block's draws do not depend
// on any other block. A position is redrawn while the obstacle's bounding sphere overlaps
// `occupied` or it is on a course to a start of `starts`. Returns an empty string, or why the
// block cannot be placed.
std::string place_random_block(const RandomBlock& block, int block_ordinal,
                               std::uint64_t world_seed, const ArenaSpec& arena,
                               SphereGrid& occupied, const StartGuard& starts,
                               std::vector<ObstacleSpec>& out);

}  // namespace cmasim::loader
