#pragma once
// The paper's numerical verification (Section 2.4) as data: a 2D field of 240 x 180 (cm), 1..4
// square obstacles of 25 cm^2 cross-section, each count at 5 random placements x 3 trials.
// Start and goal are not in the paper; by default a left-to-right crossing at mid-height, and
// trial t > 0 shifts the crossing line's height (see docs/verify.md). Everything here is in the
// field's units (cm) and frame F (origin at the lower-left corner, x right, y up).
#include <cstdint>
#include <vector>

#include "cmasim/planner/config.hpp"
#include "cmasim/planner/grid2d/geometry.hpp"

namespace cmasim::planner::verify {

using grid2d::Square;
using grid2d::Vec2;

enum class PairMode : std::uint8_t { Crossing, Random };

struct ProtocolOptions {
  double field_width = 240.0;   // [cm]
  double field_height = 180.0;  // [cm]
  int min_obstacles = 1;
  int max_obstacles = 4;
  int placements = 5;      // random placements per obstacle count
  int trials = 3;          // trials per placement
  double size_min = 5.0;   // obstacle side [cm]; 5 cm = the paper's 25 cm^2
  double size_max = 5.0;   // sides are drawn uniformly in [size_min, size_max]
  double clearance = 2.5;  // vehicle radius: every planner's obstacles grow by it [cm]
  double cell = 1.0;       // A*/Theta* grid cell [cm]
  int arc_segments = 8;    // tangent edges per quarter arc of a grown corner
  PairMode pairs = PairMode::Crossing;
  double margin = 10.0;  // crossing: start and goal this far from the side walls [cm]
  double jitter = 5.0;   // crossing: trials > 0 move start and goal heights by +-jitter [cm]
  double min_pair_distance = 60.0;  // random pairs: start and goal at least this far apart [cm]
  std::uint64_t seed = 1;
  // CMA in kinematic mode, at 1 field cm = 0.1 m (see methods.hpp).
  double cma_rate = 0.0;     // planner ticks per second; 0 keeps the default (48 Hz) [Hz]
  double time_factor = 8.0;  // a run ends unarrived after this many straight-line times
  double tolerance = 1.0;    // arrival tolerance [cm], never below one CMA step
};

struct Instance {
  int obstacles = 0;
  int placement = 0;
  int trial = 0;
  std::vector<Square> squares;
  Vec2 start_F = Vec2::Zero();
  Vec2 goal_F = Vec2::Zero();
};

// Checks the options; returns an empty string or the first problem.
std::string check_options(const ProtocolOptions& options);

// Every instance of the protocol, in (obstacles, placement, trial) order. Deterministic in
// options.seed. Obstacles lie inside the field; start and goal are cell centres, outside every
// grown obstacle and every CMA field region; a placement is redrawn until A* finds a path.
std::vector<Instance> generate_instances(const ProtocolOptions& options, const PlannerConfig& cma);

// The Fig. 4 instance: one obstacle of side `side` on the crossing line, 1 cm off-centre (a
// head-on obstacle makes the paper's goal and avoidance vectors cancel exactly).
Instance figure4_instance(const ProtocolOptions& options, double side);

// A small deterministic generator (SplitMix64), seeded from a list of integers; uniform() maps
// the top 53 bits to [0, 1) so results are the same on every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  Rng(std::uint64_t seed, std::initializer_list<std::uint64_t> salt);
  std::uint64_t next();
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

}  // namespace cmasim::planner::verify
