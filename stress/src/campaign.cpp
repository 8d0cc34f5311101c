#include "cmasim/stress/campaign.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cmasim/batch/child_pool.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/embedded_files.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim::stress {
namespace {

using Clock = std::chrono::steady_clock;  // progress, timeouts and timing only
using nlohmann::json;

constexpr const char* kSharedMesh = "models/meshes/crate.obj";

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone; nothing to report to
    done += static_cast<std::size_t>(n);
  }
}

// The world of trial `index`, loaded. Null (with `error`) if it does not load.
std::unique_ptr<const WorldSpec> load_trial(const CampaignOptions& o, int index,
                                            std::string& error) {
  Diagnostics diag;
  std::unique_ptr<const WorldSpec> spec;
  if (o.info.mode == "replay") {
    spec = load_world_file(o.world_files[index], {}, diag);
  } else {
    const TrialWorld t = generate_trial(o.info.seed, index, o.ranges);
    spec = load_world_text(t.yaml, fail_file_name(t.seed), default_world_base_dir(), {}, diag);
  }
  for (const Diagnostic& d : diag.all()) error += format_diagnostic(d) + "\n";
  return spec;
}

// In the child: run the trial and send the result. Never returns.
[[noreturn]] void child_main(const CampaignOptions& o, int index, int fd) {
  json message;
  try {
    std::string error;
    auto spec = load_trial(o, index, error);
    if (!spec) {
      TrialResult r;
      r.index = index;
      r.outcome = "load_error";
      r.failure = error;
      message = {{"result", to_json(r)}};
    } else {
      const int every = o.info.rerun_every;
      const bool rerun = every > 0 && index % every == 0;
      message = {{"result", to_json(run_trial(*spec, index, o.info.limits, rerun))}};
    }
  } catch (const std::exception& e) {
    message = {{"error", std::string("exception: ") + e.what()}};
  }
  write_all(fd, message.dump());
  ::close(fd);
  ::_exit(0);
}

std::string signal_name(int sig) {
  const char* s = ::strsignal(sig);
  return s ? s : "signal " + std::to_string(sig);
}

// A trial runs in a child process (batch::fork_child), which sends its TrialResult as JSON
// through the pool's pipe. Turns what a finished child left into a TrialResult (a crash if it sent
// nothing valid).
TrialResult collect(const CampaignOptions& o, const batch::ForkedChild& c, int status,
                    bool timed_out) {
  TrialResult r;
  if (!timed_out && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      const json j = json::parse(c.output);
      if (j.contains("result")) return trial_from_json(j.at("result"));
      r.failure = j.at("error").get<std::string>();
    } catch (const std::exception& e) {
      r.failure = std::string("unreadable result from the trial process: ") + e.what();
    }
  } else if (timed_out) {
    r.failure = "killed after " + std::to_string(o.trial_timeout_s) + " s of wall time";
  } else if (WIFSIGNALED(status)) {
    r.failure = "the trial process died of " + signal_name(WTERMSIG(status));
  } else {
    r.failure = "the trial process exited with status " + std::to_string(WEXITSTATUS(status));
  }
  r.index = c.index;
  r.outcome = timed_out ? "timeout" : "crashed";
  // The world it ran, so the report still names it.
  std::string error;
  if (auto spec = load_trial(o, c.index, error)) {
    r.seed = spec->seed;
    r.world = spec->name;
    r.obstacles = static_cast<int>(spec->obstacles.size());
    r.drones = static_cast<int>(spec->drones.size());
  }
  Violation v;
  v.kind = timed_out ? Invariant::Timeout : Invariant::Crash;
  v.body = "the trial";
  v.message = std::string(to_string(v.kind)) + ": " + r.failure;
  r.first_violations.push_back(v);
  r.violations[static_cast<int>(v.kind)] = 1;
  r.wall_time = std::chrono::duration<double>(Clock::now() - c.start).count();
  return r;
}

void print_progress(int done, int total, int failed, double elapsed_s) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? kWidth * done / total : kWidth;
  std::string bar(filled, '=');
  bar.resize(kWidth, ' ');
  const double eta = done > 0 ? elapsed_s / done * (total - done) : 0.0;
  std::fprintf(stderr, "\r[%s] %d/%d trials, %d failing, %.0f s elapsed, ETA %.0f s ", bar.c_str(),
               done, total, failed, elapsed_s, eta);
}

}  // namespace

void write_report(const OutputDir& dir, const Report& report) {
  dir.write_atomically("report.json", report_json(report).dump(2) + "\n");
  dir.write_atomically("report.md", report_markdown(report));
}

void write_fail_file(const OutputDir& dir, const CampaignOptions& options, const TrialResult& r) {
  const TrialWorld t = generate_trial(options.info.seed, r.index, options.ranges);
  // The world first, unchanged, so file:line:col in the messages point into this file.
  std::string text = t.yaml;
  text += "\n# cmasim stress: trial " + std::to_string(r.index) + " of campaign seed " +
          std::to_string(options.info.seed) + " failed (" + r.outcome + ").\n";
  for (const Violation& v : r.first_violations) text += "# " + v.message + "\n";
  text += "# Reproduce: cmasim run " + fail_file_name(r.seed) +
          "; check again: cmasim stress --replay " + fail_file_name(r.seed) + "\n";
  // The mesh path is relative to the project root (the binary embeds the file); give the
  // output directory its own copy, so the failing world runs from there. Through the folder's
  // fd, never through a link planted in the output folder.
  if (t.yaml.find(kSharedMesh) != std::string::npos) {
    const EmbeddedFile* mesh = find_builtin_file(std::string(kBuiltinPrefix) + kSharedMesh);
    if (!mesh) throw std::runtime_error(std::string("no embedded ") + kSharedMesh);
    const std::filesystem::path rel(kSharedMesh);
    OutputDir target = dir;
    for (const auto& part : rel.parent_path()) target = target.subdir(part.string());
    target.write_atomically(rel.filename().string(), mesh->text);
  }
  dir.write_atomically(fail_file_name(r.seed), text);
}

Report run_campaign(const CampaignOptions& o) {
  const auto wall_start = Clock::now();
  Report report;
  report.info = o.info;
  if (o.info.mode == "replay") report.info.trials = static_cast<int>(o.world_files.size());
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  report.jobs = jobs;
  const OutputDir out = o.out.valid()       ? o.out
                        : o.out_dir.empty() ? OutputDir()
                                            : OutputDir::open(o.out_dir);

  std::vector<int> todo;
  for (int i = 0; i < report.info.trials; ++i)
    if (in_shard(i, report.info.shard_index, report.info.shard_count)) todo.push_back(i);

  const bool show_progress = o.progress && ::isatty(STDERR_FILENO);
  int failed = 0;
  auto last_report = Clock::now();
  batch::ChildPoolOptions pool;
  pool.jobs = jobs;
  pool.timeout_s = o.trial_timeout_s;
  pool.stop = o.stop;
  pool.after_poll = [&] {
    if (show_progress)
      print_progress(static_cast<int>(report.trials.size()), static_cast<int>(todo.size()), failed,
                     std::chrono::duration<double>(Clock::now() - wall_start).count());
  };
  const auto start = [&o](int index) {
    return batch::fork_child(index, [&o, index](int fd) { child_main(o, index, fd); });
  };
  const auto finished = [&](const batch::ForkedChild& c, int status, bool timed_out) {
    TrialResult r = collect(o, c, status, timed_out);
    if (!r.passed()) {
      ++failed;
      if (out.valid() && o.info.mode == "generated") write_fail_file(out, o, r);
    }
    report.trials.push_back(std::move(r));
    std::sort(report.trials.begin(), report.trials.end(),
              [](const TrialResult& a, const TrialResult& b) { return a.index < b.index; });
    // The report on disk follows the campaign (at most once a second, and at the end).
    if (out.valid() && Clock::now() - last_report > std::chrono::seconds(1)) {
      report.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
      write_report(out, report);
      last_report = Clock::now();
    }
  };
  const bool interrupted = !batch::run_child_pool(todo, pool, start, finished);
  if (show_progress) std::fprintf(stderr, "\n");

  report.complete = !interrupted && report.trials.size() == todo.size();
  report.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (out.valid()) write_report(out, report);
  return report;
}

}  // namespace cmasim::stress
