#pragma once
// The --backend options that `cmasim sweep` and `cmasim stress` share: where the shards of a
// campaign run (this machine, a Slurm job array, GNU parallel) and how.
#include <string>
#include <vector>

#include "cmasim/batch/backends.hpp"

namespace CLI {
class App;
}

namespace cmasim::cli {

struct BackendArgs {
  std::string backend = "local";
  int shards = 0;  // 0: the backend's default
  // Slurm
  std::string partition, time;
  int cpus_per_task = 1;
  int array_limit = 0;
  std::vector<std::string> sbatch_args;
  std::string array;  // --array LIST: resubmit only these task ids
  bool no_wait = false;
  double poll = 5.0;
  // GNU parallel
  std::vector<std::string> hosts;
  std::vector<std::string> parallel_args;
};

void add_backend_options(CLI::App& cmd, BackendArgs& a);

// This process's argv as typed (from /proc/self/cmdline), for "resubmit with" messages.
std::vector<std::string> own_command_line();

// The shard count for a backend run of `units` runs or trials.
int backend_shards(const BackendArgs& a, int units);

// Runs `job` on the chosen (non-local) backend; returns the exit code. Bad options: 2.
int run_on_backend(const BackendArgs& a, batch::ShardedJob& job, int jobs);

}  // namespace cmasim::cli
