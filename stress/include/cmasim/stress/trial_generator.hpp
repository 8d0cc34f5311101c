#pragma once
// Randomized stress worlds. Each trial of a campaign is a complete world file generated from
// (campaign seed, trial index) alone, so a trial is the same whatever the job count or shard,
// and a failing one is handed back to the user as that very file.
#include <cstdint>
#include <string>

namespace cmasim::stress {

// What the generator draws from (the defaults are the campaign issue's ranges).
struct GeneratorRanges {
  int max_obstacles = 1000;
  int max_drones = 100;
  double min_radius = 0.05, max_radius = 2.0;      // obstacle bounding sizes [m]
  double min_mass = 0.1, max_mass = 100.0;         // [kg]: three orders of magnitude
  double max_speed = 30.0;                         // [m/s]
  double body_step_budget = 2.0e6;                 // (bodies x physics steps) per trial
  double min_duration = 0.5, max_duration = 20.0;  // [s]
};

struct TrialWorld {
  int index = 0;           // position in the campaign, 0-based
  std::uint64_t seed = 0;  // the world's `seed:` (names fail_<seed>.yaml)
  std::string yaml;        // a complete world file; relative paths resolve against the project
};

// The seed of trial `index` of the campaign seeded `campaign_seed`.
std::uint64_t trial_seed(std::uint64_t campaign_seed, int index);

// Generates trial `index`. The result always loads without errors (the generator checks it with
// the loader and redraws otherwise), with mesh paths relative to the project root.
TrialWorld generate_trial(std::uint64_t campaign_seed, int index,
                          const GeneratorRanges& ranges = {});

}  // namespace cmasim::stress
