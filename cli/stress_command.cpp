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
#include "cmasim/engine/atomic_file.hpp"
#include "cmasim/stress/campaign.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "world_input.hpp"

namespace cmasim::cli {
namespace {

struct StressArgs {
  int trials = 200;
  std::string seed = "1";
  int jobs = 0;
  std::string out;
  std::string shard = "1/1";
  bool force = false;
  std::vector<std::string> merge;
  std::vector<std::string> replay;
  int rerun_every = 10;
  double trial_timeout = 600.0;
  std::vector<std::string> tolerate;  // invariant kinds that do not set exit code 1
};

// "K/N" with 1 <= K <= N.
bool parse_shard(const std::string& s, int& k, int& n) {
  char slash = 0;
  std::istringstream in(s);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof()) return false;
  return n >= 1 && k >= 1 && k <= n;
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

int run_merge(const StressArgs& a, const std::string& out) {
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
  stress::Report merged;
  try {
    merged = stress::merge_reports(shards);
  } catch (const std::exception& e) {
    std::cerr << "cmasim: error: cannot merge: " << e.what() << '\n';
    return kExitBadInput;
  }
  std::filesystem::create_directories(out);
  // The fail files and the meshes they use come along.
  for (const std::string& dir : a.merge) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("fail_", 0) == 0)
        std::filesystem::copy_file(entry.path(), std::filesystem::path(out) / name,
                                   std::filesystem::copy_options::overwrite_existing);
    }
    if (std::filesystem::exists(std::filesystem::path(dir) / "models"))
      std::filesystem::copy(std::filesystem::path(dir) / "models",
                            std::filesystem::path(out) / "models",
                            std::filesystem::copy_options::recursive |
                                std::filesystem::copy_options::overwrite_existing);
  }
  stress::write_report(out, merged);
  const int code = print_outcome(merged, out, a.tolerate);
  if (merged.complete) return code;
  // Not an interruption of this command: the campaign it describes is unfinished.
  std::cerr << "cmasim: error: the merged campaign is incomplete (a shard is missing or was "
               "interrupted)\n";
  return kExitFailure;
}

}  // namespace

void register_stress_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "stress", "Randomized collision campaigns checked against physical invariants");
  auto a = std::make_shared<StressArgs>();
  cmd->add_option("--trials", a->trials, "Trials in the campaign (all shards)")
      ->check(CLI::Range(1, 1000000));
  add_seed_option(cmd, a->seed, "Campaign seed: trial i's world depends on (seed, i) only");
  cmd->add_option("--jobs,-j", a->jobs, "Trials run at once (default: every core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--out", a->out, "Output directory (default: out/stress)");
  cmd->add_option("--shard", a->shard, "Run the K-th of N slices of the campaign (K/N)");
  cmd->add_flag("--force", a->force, "Overwrite a report already in the output directory");
  auto* merge = cmd->add_option("--merge", a->merge, "Merge the shard reports in these dirs");
  auto* replay =
      cmd->add_option("--replay", a->replay, "Check these world files instead of generating");
  merge->excludes(replay);
  cmd->add_option("--rerun-every", a->rerun_every,
                  "Run every n-th trial twice to check determinism (0: never)")
      ->check(CLI::Range(0, 1000000));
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
    const std::string out = a->out.empty() ? "out/stress" : a->out;
    try {
      OutputDir::open(out);  // bad --out is bad input, found before any work
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitBadInput;
      return;
    }
    if (holds_results(out, {"report.json", "report.md"}) && !a->force) {
      std::cerr << "cmasim: error: '" << out
                << "' already holds a stress report; pass --force to overwrite it\n";
      exit_code = kExitBadInput;
      return;
    }
    if (!a->merge.empty()) {
      try {
        exit_code = run_merge(*a, out);
      } catch (const std::exception& e) {
        std::cerr << "cmasim: error: " << e.what() << '\n';
        exit_code = kExitFailure;
      }
      return;
    }

    stress::CampaignOptions o;
    std::string seed_error;
    o.info.seed = parse_seed(a->seed, seed_error).value_or(1);
    o.info.trials = a->trials;
    if (!parse_shard(a->shard, o.info.shard_index, o.info.shard_count)) {
      std::cerr << "cmasim: error: --shard must be K/N with 1 <= K <= N, not '" << a->shard
                << "'\n";
      exit_code = kExitBadInput;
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
    o.info.rerun_every = a->rerun_every;
    o.trial_timeout_s = a->trial_timeout;
    o.stop = &install_stop_handlers();
    o.progress = true;
    try {
      const stress::Report r = stress::run_campaign(o);
      exit_code = print_outcome(r, out, a->tolerate);
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitFailure;
    }
  });
}

}  // namespace cmasim::cli
