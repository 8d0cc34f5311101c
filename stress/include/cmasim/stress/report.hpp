#pragma once
// The campaign report: report.json (machine-readable) and report.md (for people). Everything
// outside its "timing" object is a pure function of the trials, so one machine, any job count,
// and merged shards all write the same report.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmasim/stress/invariants.hpp"
#include "cmasim/stress/trial.hpp"

namespace cmasim::stress {

inline constexpr const char* kGeneratorVersion = "stress-v1";

struct CampaignInfo {
  std::string mode = "generated";  // or "replay" (world files given by the user)
  std::uint64_t seed = 1;
  int trials = 0;        // in the whole campaign, all shards
  int shard_index = 1;   // K of --shard K/N, 1-based
  int shard_count = 1;   // N
  int rerun_every = 10;  // trials whose index is a multiple of this run twice (0: none)
  InvariantLimits limits;
};

struct Report {
  CampaignInfo info;
  bool complete = false;            // every trial of the shard ran (not interrupted)
  std::vector<TrialResult> trials;  // sorted by index
  // Timing: never compared.
  double wall_time = 0.0;  // [s]
  int jobs = 1;
  int shards_merged = 1;
};

// The trial indices shard K of N runs: index % N == K - 1.
bool in_shard(int index, int shard_index, int shard_count);

// Fail-file name of a failing trial.
std::string fail_file_name(std::uint64_t seed);

nlohmann::json report_json(const Report& report);
std::string report_markdown(const Report& report);
// Throws std::runtime_error (with the reason) on a malformed report.
Report report_from_json(const nlohmann::json& j);

// Merges shard reports of one campaign into the report a single run would have written.
// Throws std::runtime_error if they are not shards of the same campaign or overlap.
Report merge_reports(const std::vector<Report>& shards);

}  // namespace cmasim::stress
