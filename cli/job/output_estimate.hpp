#pragma once
// The size of what a run will write, projected from the world and the options before anything
// is written: a run whose outputs cannot fit is refused up front (exit 2, with the projected
// size), instead of filling the disk for hours and failing (docs/cli.md, "Output size").
#include <string>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

struct RunJobOptions;

// The most a run may project to write, whatever the free space: 1 TB. Past it a world is
// almost always a typo (`duration: 100000` with 16 depth sensors would write about 15 TB).
inline constexpr double kMaxProjectedOutputBytes = 1e12;

struct OutputPart {
  std::string what;  // "depth/", "trajectory.csv + obstacles.csv", ...
  double bytes = 0.0;
};

struct OutputEstimate {
  std::vector<OutputPart> parts;
  double total() const;
  std::string describe() const;  // "about 15 TB (depth/ 15 TB, frames/ 2 GB, ...)"
};

// Typical sizes measured on the shipped worlds (docs/cli.md lists them); a projection, not a
// bound: compressed outputs (PNG, MP4, zstd) depend on what is seen.
OutputEstimate estimate_outputs(const WorldSpec& spec, const RunJobOptions& job);

// Bytes free to an unprivileged writer on the file system that `out` (or, if it does not exist
// yet, its nearest existing parent folder) is on; negative if that cannot be told.
double free_bytes_for(const std::string& out);

// Empty if the projected outputs fit under kMaxProjectedOutputBytes and (job.space_check) in the
// free space of `job.out`'s file system; else the refusal, naming the projected size.
std::string check_output_size(const WorldSpec& spec, const RunJobOptions& job);

}  // namespace cmasim
