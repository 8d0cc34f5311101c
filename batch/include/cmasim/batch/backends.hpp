#pragma once
// Running the shards of a campaign on Slurm (a job array and a dependent merge job, submitted
// with sbatch and followed with squeue) or over GNU parallel (one host or -S hosts). Each shard
// is a cmasim process that writes its own shard file; completeness always comes from those
// files (Slurm without accounting has no sacct, and an exit status says nothing about what was
// written). The campaign describes itself through ShardedJob.
#include <atomic>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace cmasim::batch {

struct ShardedJob {
  std::string kind;  // "sweep", "stress": names jobs and messages
  std::string dir;   // the campaign's output directory (absolute); scripts go below it
  int shards = 1;    // N
  // The cmasim argv of one shard. Slurm: the index comes from SLURM_ARRAY_TASK_ID (the argv
  // carries --shards N); GNU parallel: `--shard K/N` is appended (parallel_job_file).
  std::vector<std::string> slurm_task_argv;
  std::vector<std::string> parallel_task_argv;
  std::vector<std::string> merge_argv;        // the dependent merge job's argv (Slurm)
  std::function<bool(int k)> shard_complete;  // k = 1..N, read from the shard's own file
  std::function<int()> merge_here;            // merges in this process; returns an exit code
  std::vector<std::string> again_argv;        // this command again (for "resubmit with")
};

struct SlurmOptions {
  std::string partition;  // empty: the cluster's default
  std::string time;       // per array task, sbatch --time syntax; empty: the default
  int cpus_per_task = 1;
  int array_limit = 0;                    // %limit: array tasks running at once; 0: no limit
  std::vector<std::string> sbatch_args;   // extra sbatch arguments, passed through as argv
  std::optional<std::vector<int>> tasks;  // --array LIST: submit only these task ids
  bool wait = true;                       // follow with squeue until done, then merge
  double poll_seconds = 5.0;
  const std::atomic<bool>* stop = nullptr;
};

struct ParallelOptions {
  int jobs = 0;                            // shards at once per host; 0: one per core
  std::vector<std::string> hosts;          // -S: empty means this host only
  std::vector<std::string> parallel_args;  // extra arguments for parallel, as argv
};

// The job-array and merge scripts (written under DIR/slurm/).
std::string slurm_array_script(const ShardedJob& job, const SlurmOptions& options);
std::string slurm_merge_script(const ShardedJob& job, const SlurmOptions& options);

// GNU parallel's input: one NUL-terminated record per shard, each the whole command line of
// that shard for a POSIX shell (`exec ARGV... --shard K/N`, every word quoted). Parallel runs
// such a record as it is, where it would expand replacement strings ({}, {/}, {#}, {=perl=}...)
// in a command template, -q or not: no path of the user's is ever part of a template. Throws
// std::invalid_argument for an argument with a NUL byte (it would end the record).
std::string parallel_job_file(const ShardedJob& job);

// The shard ids 0..N-1 whose shard file is missing or incomplete.
std::vector<int> incomplete_tasks(const ShardedJob& job);

// Return exit codes: 0 done and merged (or submitted, with --no-wait), 1 tasks missing or
// failed (reported with the command that resubmits only those), 2 bad options, 130
// interrupted while following (the jobs keep running).
int run_slurm(const ShardedJob& job, const SlurmOptions& options, std::ostream& out,
              std::ostream& err);
int run_parallel(const ShardedJob& job, const ParallelOptions& options, std::ostream& out,
                 std::ostream& err);

}  // namespace cmasim::batch
