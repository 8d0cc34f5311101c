#include "backend_options.hpp"

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <iterator>

#include "arg_checks.hpp"
#include "cmasim/batch/process.hpp"
#include "cmasim/batch/shards.hpp"
#include "interrupt.hpp"

namespace cmasim::cli {

namespace {

// What goes into the job scripts cmasim writes (an #SBATCH line, a comment) must stay on its
// line: a newline in --sbatch-arg would start a command that every array task runs.
CLI::Validator one_line() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!batch::has_control_byte(text)) return {};
        return "must not contain control characters (newline, tab, ESC, ...), got '" +
               batch::printable(text) + "'";
      },
      "TEXT");
}

}  // namespace

void add_backend_options(CLI::App& cmd, BackendArgs& a) {
  cmd.add_option("--backend", a.backend,
                 "Where the shards run: local (a process pool here), slurm (a job array and a "
                 "dependent merge job), parallel (GNU parallel, here or over -S hosts)")
      ->check(CLI::IsMember({"local", "slurm", "parallel"}));
  cmd.add_option("--shards", a.shards,
                 "Number of shards (array tasks, parallel jobs); inside a Slurm array task: the "
                 "array's size, the shard index being SLURM_ARRAY_TASK_ID + 1 (at most " +
                     std::to_string(batch::kMaxShards) + ")")
      ->check(integer_in(1, batch::kMaxShards));
  cmd.add_option("--partition", a.partition, "slurm: sbatch --partition")->check(one_line());
  cmd.add_option("--time", a.time, "slurm: sbatch --time of each array task (e.g. 02:00:00)")
      ->check(one_line());
  cmd.add_option("--cpus-per-task", a.cpus_per_task,
                 "slurm: sbatch --cpus-per-task; each task runs that many at once")
      ->check(integer_in(1, 4096));
  cmd.add_option("--array-limit", a.array_limit,
                 "slurm: at most this many array tasks at once (%limit)")
      ->check(integer_in(1, 1000000));
  cmd.add_option("--sbatch-arg", a.sbatch_args,
                 "slurm: an extra sbatch argument, passed through as is (repeatable)")
      ->allow_extra_args(false)
      ->check(one_line());
  cmd.add_option("--array", a.array,
                 "slurm: submit only these array task ids (Slurm syntax, e.g. 3,17 or 0-4); by "
                 "default every task whose shard is not complete");
  cmd.add_flag("--no-wait", a.no_wait, "slurm: return once submitted; print the job ids");
  cmd.add_option("--poll", a.poll, "slurm: seconds between squeue calls while following")
      ->check(number_in(0.2, 3600.0, false, "s"));
  cmd.add_option("-S,--hosts", a.hosts,
                 "parallel: run on these ssh hosts (parallel -S); ':' is this host")
      ->allow_extra_args(false);
  cmd.add_option("--parallel-arg", a.parallel_args,
                 "parallel: an extra GNU parallel argument, passed through as is (repeatable)")
      ->allow_extra_args(false);
}

std::vector<std::string> own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> argv;
  std::string cur;
  for (char c : all) {
    if (c == '\0') {
      argv.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) argv.push_back(cur);
  return argv;
}

int backend_shards(const BackendArgs& a, int units) {
  if (a.shards > 0) return a.shards;
  // Slurm's default MaxArraySize is 1001; GNU parallel gains nothing from more jobs than it
  // runs at once times a few.
  return std::max(1, std::min(units, a.backend == "slurm" ? 1000 : 64));
}

int run_on_backend(const BackendArgs& a, batch::ShardedJob& job, int jobs) {
  job.again_argv = own_command_line();
  if (a.backend == "slurm") {
    batch::SlurmOptions o;
    o.partition = a.partition;
    o.time = a.time;
    o.cpus_per_task = a.cpus_per_task;
    o.array_limit = a.array_limit;
    o.sbatch_args = a.sbatch_args;
    o.wait = !a.no_wait;
    o.poll_seconds = a.poll;
    o.stop = &install_stop_handlers();
    if (!a.array.empty()) {
      o.tasks = batch::parse_array_list(a.array, job.shards);
      if (!o.tasks) {
        std::cerr << "cmasim: error: --array must list task ids in 0-" << job.shards - 1
                  << " in Slurm's syntax (3,17 or 0-4), not '" << a.array << "'\n";
        return 2;
      }
    }
    return batch::run_slurm(job, o, std::cout, std::cerr);
  }
  batch::ParallelOptions o;
  o.jobs = jobs;
  o.hosts = a.hosts;
  o.parallel_args = a.parallel_args;
  return batch::run_parallel(job, o, std::cout, std::cerr);
}

}  // namespace cmasim::cli
