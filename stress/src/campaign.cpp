#include "cmasim/stress/campaign.hpp"

#include <poll.h>
#include <signal.h>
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

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim::stress {
namespace {

using Clock = std::chrono::steady_clock;  // progress, timeouts and timing only
using nlohmann::json;

constexpr const char* kSharedMesh = "models/meshes/crate.obj";

// A trial running in a child process, which sends its TrialResult as JSON through a pipe.
struct Child {
  pid_t pid = -1;
  int fd = -1;
  int index = 0;
  std::string output;
  Clock::time_point start;
};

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
  // The parent decides about interruption; the child just dies with the default action.
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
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

Child spawn(const CampaignOptions& o, int index) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    child_main(o, index, fds[1]);
  }
  ::close(fds[1]);
  return Child{pid, fds[0], index, {}, Clock::now()};
}

std::string signal_name(int sig) {
  const char* s = ::strsignal(sig);
  return s ? s : "signal " + std::to_string(sig);
}

// Turns what a finished child left into a TrialResult (a crash if it sent nothing valid).
TrialResult collect(const CampaignOptions& o, const Child& c, int status, bool timed_out) {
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

void write_report(const std::string& dir, const Report& report) {
  write_file_atomically(dir + "/report.json", report_json(report).dump(2) + "\n");
  write_file_atomically(dir + "/report.md", report_markdown(report));
}

void write_fail_file(const std::string& dir, const CampaignOptions& options, const TrialResult& r) {
  const TrialWorld t = generate_trial(options.info.seed, r.index, options.ranges);
  // The world first, unchanged, so file:line:col in the messages point into this file.
  std::string text = t.yaml;
  text += "\n# cmasim stress: trial " + std::to_string(r.index) + " of campaign seed " +
          std::to_string(options.info.seed) + " failed (" + r.outcome + ").\n";
  for (const Violation& v : r.first_violations) text += "# " + v.message + "\n";
  text += "# Reproduce: cmasim run " + fail_file_name(r.seed) +
          "; check again: cmasim stress --replay " + fail_file_name(r.seed) + "\n";
  // The mesh path is relative to the project root; give the output directory its own copy.
  // Through the folder's fd, never through a link planted in the output folder.
  if (t.yaml.find(kSharedMesh) != std::string::npos) {
    const std::string source = default_world_base_dir() + "/" + kSharedMesh;
    std::ifstream in(source, std::ios::binary);
    std::ostringstream mesh;
    mesh << in.rdbuf();
    if (!in) throw std::runtime_error("cannot read " + source);
    const std::filesystem::path rel(kSharedMesh);
    OutputDir target = OutputDir::open(dir);
    for (const auto& part : rel.parent_path()) target = target.subdir(part.string());
    target.write_atomically(rel.filename().string(), mesh.str());
  }
  write_file_atomically(dir + "/" + fail_file_name(r.seed), text);
}

Report run_campaign(const CampaignOptions& o) {
  const auto wall_start = Clock::now();
  Report report;
  report.info = o.info;
  if (o.info.mode == "replay") report.info.trials = static_cast<int>(o.world_files.size());
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  report.jobs = jobs;
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir);

  std::vector<int> todo;
  for (int i = 0; i < report.info.trials; ++i)
    if (in_shard(i, report.info.shard_index, report.info.shard_count)) todo.push_back(i);

  const bool show_progress = o.progress && ::isatty(STDERR_FILENO);
  std::vector<Child> running;
  std::size_t next = 0;
  int failed = 0;
  bool interrupted = false;
  auto last_report = Clock::now();
  const auto stopping = [&] { return o.stop && o.stop->load(std::memory_order_relaxed); };
  const auto finish_trial = [&](TrialResult r) {
    if (!r.passed()) {
      ++failed;
      if (!o.out_dir.empty() && o.info.mode == "generated") write_fail_file(o.out_dir, o, r);
    }
    report.trials.push_back(std::move(r));
    std::sort(report.trials.begin(), report.trials.end(),
              [](const TrialResult& a, const TrialResult& b) { return a.index < b.index; });
    // The report on disk follows the campaign (at most once a second, and at the end).
    if (!o.out_dir.empty() && Clock::now() - last_report > std::chrono::seconds(1)) {
      report.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
      write_report(o.out_dir, report);
      last_report = Clock::now();
    }
  };

  while (next < todo.size() || !running.empty()) {
    if (stopping()) {
      interrupted = true;
      for (Child& c : running) ::kill(c.pid, SIGKILL);
      for (Child& c : running) {
        ::close(c.fd);
        ::waitpid(c.pid, nullptr, 0);
      }
      running.clear();
      break;
    }
    while (static_cast<int>(running.size()) < jobs && next < todo.size())
      running.push_back(spawn(o, todo[next++]));

    // Wait for output from any child (or a tick to check the stop flag and timeouts).
    std::vector<pollfd> fds;
    for (const Child& c : running) fds.push_back({c.fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), 200);
    if (ready < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    // fds[j] belongs to the child that was running[j] when poll() was called; k follows the
    // children as finished ones are erased. (Reading a child by a finished one's revents would
    // block on a running child until it ended, and leave the other job slots idle.)
    for (std::size_t j = 0, k = 0; j < fds.size(); ++j) {
      Child& c = running[k];
      bool done = false, timed_out = false;
      if (ready > 0 && (fds[j].revents & (POLLIN | POLLHUP | POLLERR))) {
        char buf[1 << 14];
        const ssize_t n = ::read(c.fd, buf, sizeof buf);
        if (n > 0) c.output.append(buf, static_cast<std::size_t>(n));
        if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) done = true;
      }
      if (!done &&
          std::chrono::duration<double>(Clock::now() - c.start).count() > o.trial_timeout_s) {
        ::kill(c.pid, SIGKILL);
        done = timed_out = true;
      }
      if (!done) {
        ++k;
        continue;
      }
      ::close(c.fd);
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (stopping() && !timed_out && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        // Killed by the user's Ctrl-C along with us: not a finding.
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        continue;
      }
      TrialResult r = collect(o, c, status, timed_out);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      finish_trial(std::move(r));
    }
    fds.clear();
    if (show_progress)
      print_progress(static_cast<int>(report.trials.size()), static_cast<int>(todo.size()), failed,
                     std::chrono::duration<double>(Clock::now() - wall_start).count());
  }
  if (show_progress) std::fprintf(stderr, "\n");

  report.complete = !interrupted && report.trials.size() == todo.size();
  report.wall_time = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (!o.out_dir.empty()) write_report(o.out_dir, report);
  return report;
}

}  // namespace cmasim::stress
