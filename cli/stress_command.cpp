// cmasim stress: randomized collision campaigns checked against physical invariants.
//   cmasim stress [--trials N] [--seed S] [--jobs J] [--out DIR] [--shard K/N] [--force]
//   cmasim stress --replay WORLD... [--out DIR]
//   cmasim stress --merge DIR... --out DIR
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "arg_checks.hpp"
#include "backend_options.hpp"
#include "cmasim/batch/process.hpp"
#include "cmasim/batch/shards.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/stress/campaign.hpp"
#include "cmasim/stress/shard_files.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "output_guard.hpp"
#include "world_input.hpp"

namespace cmasim::cli {
namespace {

struct StressArgs {
  int trials = 200;
  std::string seed_text = "1";  // --seed, checked by parse_seed
  std::uint64_t seed = 1;
  int jobs = 0;
  std::string out;
  std::string shard;  // K/N; empty: from the Slurm array environment (or the whole campaign)
  bool force = false;
  std::vector<std::string> merge;
  std::vector<std::string> replay;
  int rerun_every = 10;
  double trial_timeout = 600.0;
  std::vector<std::string> tolerate;  // invariant kinds that do not set exit code 1
  bool shard_subdir = false;          // write into OUT/shards/shard-K-of-N/ (what the backends run)
  bool merge_shards = false;          // --merge OUT/shards/shard-K-of-N for K = 1..--shards
  BackendArgs backend;
};

std::string shard_name(int k, int n) {
  return "shard-" + std::to_string(k) + "-of-" + std::to_string(n);
}

std::string shard_dir(const std::string& out, int k, int n) {
  return out + "/shards/" + shard_name(k, n);
}

// OUT/shards/shard-K-of-N/, created and opened folder by folder below OUT: never through a link
// planted at shards/ or at the shard's name.
OutputDir open_shard_dir(const OutputDir& out, int k, int n) {
  return out.subdir("shards").subdir(shard_name(k, n));
}

// Shard K/N of this campaign is in its directory, complete.
bool stress_shard_complete(const StressArgs& a, const std::string& out, int k, int n) {
  std::ifstream in(shard_dir(out, k, n) + "/report.json");
  if (!in) return false;
  try {
    const stress::Report r = stress::report_from_json(nlohmann::json::parse(in));
    return r.complete && r.info.seed == a.seed && r.info.trials == a.trials &&
           r.info.rerun_every == a.rerun_every && r.info.shard_index == k &&
           r.info.shard_count == n;
  } catch (const std::exception&) {
    return false;
  }
}

int print_outcome(const stress::Report& r, const std::string& out,
                  const std::vector<std::string>& tolerate) {
  const nlohmann::json j = stress::report_json(r);
  // An interrupted campaign says so first: its counts are of the trials that ran.
  std::cout << (r.complete ? "stress: " : "stress: INTERRUPTED (incomplete): ")
            << j["trials_run"].get<int>() << " trials, " << j["trials_failed"].get<int>()
            << " failed";
  bool failing = false;
  for (const auto& [kind, n] : j["violations"]["trials"].items()) {
    if (n.get<int>() == 0) continue;
    const bool tolerated = std::find(tolerate.begin(), tolerate.end(), kind) != tolerate.end();
    std::cout << ", " << kind << " in " << n.get<int>() << (tolerated ? " (tolerated)" : "");
    failing = failing || !tolerated;
  }
  std::cout << "; report in " << out << "/report.md\n";
  if (!r.complete) {
    std::cerr << "cmasim: stress interrupted after " << j["trials_run"].get<int>()
              << " trials; the report is marked incomplete and no verdict is given\n";
    return kExitInterrupted;
  }
  return failing ? kExitFailure : kExitOk;
}

int merge_into(const std::vector<stress::Report>& shards, const StressArgs& a,
               const OutputDir& out);

int run_merge(const StressArgs& a, const OutputDir& out) {
  std::vector<stress::Report> shards;
  for (const std::string& dir : a.merge) {
    const std::string path = dir + "/report.json";
    std::ifstream in(path);
    if (!in) {
      std::cerr << "cmasim: error: cannot read '" << path << "'\n";
      return kExitBadInput;
    }
    try {
      shards.push_back(stress::report_from_json(nlohmann::json::parse(in)));
    } catch (const std::exception& e) {
      std::cerr << path << ": error: " << e.what() << '\n';
      return kExitBadInput;
    }
  }
  return merge_into(shards, a, out);
}

int merge_into(const std::vector<stress::Report>& shards, const StressArgs& a,
               const OutputDir& out) {
  stress::Report merged;
  try {
    merged = stress::merge_reports(shards);
  } catch (const std::exception& e) {
    std::cerr << "cmasim: error: cannot merge: " << e.what() << '\n';
    return kExitBadInput;
  }
  // The fail files and the meshes they use come along (regular files only, through out's fd).
  for (const std::string& dir : a.merge) stress::copy_shard_files(dir, out);
  stress::write_report(out, merged);
  const int code = print_outcome(merged, out.path(), a.tolerate);
  if (merged.complete) return code;
  // Not an interruption of this command: the campaign it describes is unfinished.
  std::cerr << "cmasim: error: the merged campaign is incomplete (a shard is missing or was "
               "interrupted)\n";
  return kExitFailure;
}

// --backend slurm|parallel: the campaign's shards run as array tasks or parallel jobs, each
// into OUT/shards/shard-K-of-N/, and are merged into OUT.
int run_elsewhere(const StressArgs& a, const std::string& out) {
  const std::string exe = batch::self_executable();
  const std::string dir = std::filesystem::absolute(out).lexically_normal().string();
  batch::ShardedJob job;
  job.kind = "stress";
  job.dir = dir;
  job.shards = backend_shards(a.backend, a.trials);
  const std::vector<std::string> campaign = {exe,
                                             "stress",
                                             "--trials",
                                             std::to_string(a.trials),
                                             "--seed",
                                             std::to_string(a.seed),
                                             "--rerun-every",
                                             std::to_string(a.rerun_every),
                                             "--trial-timeout",
                                             std::to_string(a.trial_timeout),
                                             "--out",
                                             dir,
                                             "--shard-subdir",
                                             "--force"};
  job.slurm_task_argv = campaign;
  job.slurm_task_argv.insert(
      job.slurm_task_argv.end(),
      {"--shards", std::to_string(job.shards), "--jobs", std::to_string(a.backend.cpus_per_task)});
  job.parallel_task_argv = campaign;
  job.parallel_task_argv.insert(job.parallel_task_argv.end(), {"--jobs", "1"});
  const int n = job.shards;
  // The shard folders are named by N, not listed: N paths could pass Linux's limit on a
  // command line (ARG_MAX), and the merge job's would fail.
  job.merge_argv = {exe, "stress",   "--force",         "--out",
                    dir, "--shards", std::to_string(n), "--merge-shards"};
  for (const std::string& t : a.tolerate)
    job.merge_argv.insert(job.merge_argv.end(), {"--tolerate", t});
  job.shard_complete = [a, dir, n](int k) { return stress_shard_complete(a, dir, k, n); };
  job.merge_here = [a, dir, n] {
    StressArgs m = a;
    m.merge.clear();
    for (int k = 1; k <= n; ++k) m.merge.push_back(shard_dir(dir, k, n));
    try {
      return run_merge(m, OutputDir::open(dir));
    } catch (const OutputDirError& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      return kExitBadInput;
    }
  };
  return run_on_backend(a.backend, job, a.jobs);
}

}  // namespace

void register_stress_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "stress", "Randomized collision campaigns checked against physical invariants");
  auto a = std::make_shared<StressArgs>();
  cmd->add_option("--trials", a->trials, "Trials in the campaign (all shards)")
      ->check(integer_in(1, 1000000));
  add_seed_option(cmd, a->seed_text, "Campaign seed: trial i's world depends on (seed, i) only");
  cmd->add_option("--jobs,-j", a->jobs, "Trials run at once (default: every core)")
      ->check(integer_in(1, 1024));
  cmd->add_option("--out", a->out, "Output directory (default: out/stress)");
  cmd->add_option("--shard", a->shard,
                  "Run the K-th of N slices of the campaign (K/N); inside a Slurm array task the "
                  "default comes from SLURM_ARRAY_TASK_ID (see --shards)");
  cmd->add_flag("--shard-subdir", a->shard_subdir,
                "Write the shard's report into OUT/shards/shard-K-of-N/ (as the slurm and "
                "parallel backends do)");
  add_backend_options(*cmd, a->backend);
  cmd->add_flag("--force", a->force, "Overwrite a report already in the output directory");
  auto* merge = cmd->add_option("--merge", a->merge, "Merge the shard reports in these dirs");
  auto* merge_shards = cmd->add_flag(
      "--merge-shards", a->merge_shards,
      "Merge OUT/shards/shard-K-of-N/ for K = 1..N of --shards N (the slurm merge job's way)");
  merge_shards->excludes(merge);
  auto* replay =
      cmd->add_option("--replay", a->replay, "Check these world files instead of generating");
  merge->excludes(replay);
  merge_shards->excludes(replay);
  cmd->add_option("--rerun-every", a->rerun_every,
                  "Run every n-th trial twice to check determinism (0: never)")
      ->check(integer_in(0, 1000000));
  cmd->add_option("--trial-timeout", a->trial_timeout, "Wall seconds before a trial counts as hung")
      ->check(number_in(0.0, 1e9, true, "s"));
  std::vector<std::string> kinds;
  for (int k = 0; k < stress::kInvariantCount; ++k)
    kinds.emplace_back(stress::to_string(static_cast<stress::Invariant>(k)));
  cmd->add_option("--tolerate", a->tolerate,
                  "Invariant kinds reported but not failing the exit code (for tracking a known "
                  "finding in CI; the report is unchanged)")
      ->check(CLI::IsMember(kinds));

  cmd->callback([a, &exit_code] {
    std::string out = a->out.empty() ? "out/stress" : a->out;
    OutputDir out_dir;
    const NewFolderGuard new_folder(out);  // a folder made here and left empty goes again
    try {
      out_dir = OutputDir::open(out);  // bad --out is bad input, found before any work
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitBadInput;
      return;
    }
    std::string seed_error;
    a->seed = parse_seed(a->seed_text, seed_error).value_or(1);  // checked by its validator
    if (a->merge_shards) {
      if (a->backend.shards < 1) {
        std::cerr << "cmasim: error: --merge-shards needs --shards N (how many to merge)\n";
        exit_code = kExitBadInput;
        return;
      }
      for (int k = 1; k <= a->backend.shards; ++k)
        a->merge.push_back(shard_dir(out, k, a->backend.shards));
    }
    const bool local = a->backend.backend == "local";
    if (!local && (!a->merge.empty() || !a->replay.empty() || !a->shard.empty())) {
      std::cerr << "cmasim: error: --backend " << a->backend.backend
                << " runs a whole generated campaign (no --merge, --replay or --shard)\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!local) {
      exit_code = run_elsewhere(*a, out);
      return;
    }
    stress::CampaignOptions o;
    o.info.seed = a->seed;
    o.info.trials = a->trials;
    if (a->merge.empty() && a->replay.empty()) {
      std::string error;
      const auto shard = batch::choose_shard(a->shard, a->backend.shards, error);
      if (!shard) {
        std::cerr << "cmasim: error: " << error << '\n';
        exit_code = kExitBadInput;
        return;
      }
      o.info.shard_index = shard->index;
      o.info.shard_count = shard->count;
      if (a->shard_subdir) {
        // A backend may start a shard again (GNU parallel --resume-failed re-runs a shard that
        // exited 1 for a finding): a complete report of this campaign is the answer.
        if (stress_shard_complete(*a, out, shard->index, shard->count)) {
          out = shard_dir(out, shard->index, shard->count);
          std::ifstream in(out + "/report.json");
          std::cout << "stress: shard " << shard->index << "/" << shard->count
                    << " is complete already\n";
          exit_code =
              print_outcome(stress::report_from_json(nlohmann::json::parse(in)), out, a->tolerate);
          return;
        }
        out_dir = open_shard_dir(out_dir, shard->index, shard->count);  // main: exit 2
        out = shard_dir(out, shard->index, shard->count);
      }
      if (batch::fail_shard_on_purpose(*shard)) {
        exit_code = kExitFailure;
        return;
      }
    }
    if (holds_results(out, {"report.json", "report.md"}) && !a->force) {
      std::cerr << "cmasim: error: " << already_holds_results(out) << '\n';
      exit_code = kExitBadInput;
      return;
    }
    if (!a->merge.empty()) {
      try {
        exit_code = run_merge(*a, out_dir);
      } catch (const OutputDirError& e) {  // a link planted in --out
        std::cerr << "cmasim: error: " << e.what() << '\n';
        exit_code = kExitBadInput;
      } catch (const std::exception& e) {
        std::cerr << "cmasim: error: " << e.what() << '\n';
        exit_code = kExitFailure;
      }
      return;
    }

    if (!a->replay.empty()) {
      // Every file must load before anything runs: bad input is reported all at once.
      bool ok = true;
      for (const std::string& f : a->replay) {
        if (f.empty()) {
          std::cerr << "cmasim: error: a --replay file name is empty (an unset shell variable?)\n";
          ok = false;
          continue;
        }
        ok = load_world_for_cli(f, {}) != nullptr && ok;
      }
      if (!ok) {
        exit_code = kExitBadInput;
        return;
      }
      o.info.mode = "replay";
      o.world_files = a->replay;
      o.info.shard_index = o.info.shard_count = 1;
    }
    o.jobs = a->jobs;
    o.out_dir = out;
    o.out = out_dir;
    o.info.rerun_every = a->rerun_every;
    o.trial_timeout_s = a->trial_timeout;
    o.stop = &install_stop_handlers();
    o.progress = true;
    try {
      const stress::Report r = stress::run_campaign(o);
      exit_code = print_outcome(r, out, a->tolerate);
    } catch (const OutputDirError& e) {  // a link planted in --out
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitFailure;
    }
  });
}

}  // namespace cmasim::cli
