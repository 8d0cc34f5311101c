#pragma once
// Which shard of a campaign this process runs, and Slurm's array-index lists.
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cmasim::batch {

// The most shards a campaign is split into (--shards). It keeps every per-shard list cmasim
// hands to another program small: Slurm's --array list of the tasks to resubmit (at worst
// every other id, 24 KB, under Linux's 128 KiB limit on one argument) and GNU parallel's job
// file. Slurm's own default MaxArraySize is 1001.
inline constexpr int kMaxShards = 10000;

struct ShardChoice {
  int index = 1;       // K, 1-based
  int count = 1;       // N
  std::string source;  // "--shard", "SLURM_ARRAY_TASK_ID", "" (whole campaign)
};

using EnvLookup = std::function<const char*(const char*)>;

// The shard to run:
//  - `explicit_kn` ("K/N", 1 <= K <= N), when given, always wins;
//  - else, inside a Slurm array task (SLURM_ARRAY_TASK_ID set) with `shards` > 0: the array was
//    submitted as --array=0-(shards-1) (or a subset of it, on resubmission), so K = ID + 1,
//    N = shards;
//  - else, inside an array task: K = ID - SLURM_ARRAY_TASK_MIN + 1, N = SLURM_ARRAY_TASK_COUNT,
//    which needs a contiguous array (COUNT = MAX - MIN + 1; a resubmitted subset is not);
//  - else 1/1.
// nullopt with `error` set for a malformed value or a non-contiguous array.
std::optional<ShardChoice> choose_shard(const std::string& explicit_kn, int shards,
                                        const EnvLookup& env, std::string& error);
std::optional<ShardChoice> choose_shard(const std::string& explicit_kn, int shards,
                                        std::string& error);  // from the process environment

// "K/N" with 1 <= K <= N.
bool parse_shard(const std::string& s, int& k, int& n);

// Slurm's array syntax for a set of task ids: "3,17", "0-4,9" (sorted, duplicates dropped).
std::string format_array_list(std::vector<int> ids);
// Parses "3,17" / "0-4,9" into ids in [0, limit); nullopt if malformed or out of range.
std::optional<std::vector<int>> parse_array_list(const std::string& s, int limit);

// Test hook for the scale-out CI: if CMASIM_TEST_FAIL_SHARD is K (a whole number) and this
// process runs shard K of N > 1, prints why and returns true (the caller exits 1 before doing
// any work), so CI can check that a failed array task is reported and resubmitted.
bool fail_shard_on_purpose(const ShardChoice& shard);

}  // namespace cmasim::batch
