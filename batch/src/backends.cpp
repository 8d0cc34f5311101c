#include "cmasim/batch/backends.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cmasim/batch/process.hpp"
#include "cmasim/batch/shards.hpp"
#include "cmasim/outdir/output_dir.hpp"

namespace cmasim::batch {
namespace {

namespace fs = std::filesystem;

// sbatch reads #SBATCH lines itself, splitting at white space and ending the line at a '#'
// (measured with Slurm 22.05: an --output of 'o{#}' put the logs in 'o{'): values there must be
// one word without '#', and a control byte (a newline above all) would end the line.
void check_word(const std::string& what, const std::string& v) {
  if (v.find_first_of(" '\"\\#") != std::string::npos || has_control_byte(v))
    throw std::invalid_argument(what +
                                " must be a single word without quotes, backslashes or '#' "
                                "(sbatch reads it from an #SBATCH line), not '" +
                                printable(v) + "'");
}

// Refused up front by the command line; checked again here, where they meet the script.
void check_sbatch_args(const std::vector<std::string>& args) {
  for (const std::string& a : args)
    if (has_control_byte(a))
      throw std::invalid_argument("--sbatch-arg '" + printable(a) +
                                  "' contains a control character (a newline, tab, ESC, ...)");
}

// The log folder as sbatch's --output filename pattern: '%' starts a replacement symbol there
// (%j, %A, %u, ...), so a folder named 'o%j' would put the logs in another folder; "%%" is a
// plain '%'.
std::string log_pattern_folder(const ShardedJob& job) {
  const std::string logs = (fs::path(job.dir) / "slurm" / "logs").string();
  check_word("the output directory (in #SBATCH --output)", logs);
  std::string out;
  for (const char c : logs) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

std::string job_name(const ShardedJob& job) {
  return "cmasim-" + job.kind;
}

// OUT/<name>/ (and OUT/<name>/<sub>/, for the program to write into), created and opened below
// the output folder's fd: never through a link planted there (docs/security.md). A folder that
// cannot be used is bad input (exit 2).
std::optional<OutputDir> backend_dir(const ShardedJob& job, const std::string& name,
                                     const char* sub, std::ostream& err) {
  try {
    OutputDir dir = OutputDir::open(job.dir).subdir(name);
    if (sub != nullptr) dir.subdir(sub);
    return dir;
  } catch (const OutputDirError& e) {
    err << "cmasim: error: " << e.what() << '\n';
    return std::nullopt;
  }
}

std::string header(const ShardedJob& job, const SlurmOptions& o, const std::string& name,
                   const std::string& output) {
  std::string s = "#!/bin/bash\n";
  s += "#SBATCH --job-name=" + name + "\n";
  s += "#SBATCH --output=" + output + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  (void)job;
  return s;
}

// "123" or "123;cluster" from sbatch --parsable.
std::string parse_job_id(const std::string& out) {
  std::string id = out.substr(0, out.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: '" + out + "'");
  return id;
}

std::string submit(const std::vector<std::string>& argv, std::ostream& err) {
  const ProcessResult r = run_process(argv);
  if (!r.ok()) {
    err << "cmasim: error: " << shell_line(argv) << " failed (" << r.describe() << "):\n" << r.err;
    throw std::runtime_error("sbatch failed");
  }
  return parse_job_id(r.out);
}

bool stopping(const std::atomic<bool>* stop) {
  return stop && stop->load(std::memory_order_relaxed);
}

std::string again_with(const ShardedJob& job, const std::string& extra) {
  std::vector<std::string> argv = job.again_argv;
  // A previous --array choice does not carry over.
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (argv[i].rfind("--array=", 0) == 0) {
      argv.erase(argv.begin() + static_cast<std::ptrdiff_t>(i--));
    } else if (argv[i] == "--array" && i + 1 < argv.size()) {
      argv.erase(argv.begin() + static_cast<std::ptrdiff_t>(i),
                 argv.begin() + static_cast<std::ptrdiff_t>(i) + 2);
      --i;
    }
  }
  if (!extra.empty()) argv.push_back(extra);
  return shell_line(argv);
}

}  // namespace

std::string slurm_array_script(const ShardedJob& job, const SlurmOptions& o) {
  check_word("--partition", o.partition);
  check_word("--time", o.time);
  std::string s = header(job, o, job_name(job), log_pattern_folder(job) + "/%A_%a.out");
  std::string array = "0-" + std::to_string(job.shards - 1);
  if (o.array_limit > 0) array += "%" + std::to_string(o.array_limit);
  s += "#SBATCH --array=" + array + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  s += "# Written by cmasim " + job.kind + " --backend slurm: one array task per shard (" +
       std::to_string(job.shards) +
       " shards). The task's shard is SLURM_ARRAY_TASK_ID + 1;\n"
       "# a task writes only its shard file and the runs it owns, so tasks never share a file.\n";
  check_sbatch_args(o.sbatch_args);
  // A comment ends at a newline: whatever its bytes, the line stays one comment.
  if (!o.sbatch_args.empty())
    s += "# Submitted with these sbatch arguments too: " + printable(shell_line(o.sbatch_args)) +
         "\n";
  s += "exec " + shell_line(job.slurm_task_argv) + "\n";
  return s;
}

std::string slurm_merge_script(const ShardedJob& job, const SlurmOptions& o) {
  std::string s =
      header(job, o, job_name(job) + "-merge", log_pattern_folder(job) + "/merge_%j.out");
  s += "#SBATCH --cpus-per-task=1\n";
  s += "# Written by cmasim " + job.kind +
       " --backend slurm: merges the shard files once the array has ended (afterany), and\n"
       "# reports any shard that is missing.\n";
  s += "exec " + shell_line(job.merge_argv) + "\n";
  return s;
}

std::vector<int> incomplete_tasks(const ShardedJob& job) {
  std::vector<int> ids;
  for (int k = 1; k <= job.shards; ++k)
    if (!job.shard_complete(k)) ids.push_back(k - 1);
  return ids;
}

int run_slurm(const ShardedJob& job, const SlurmOptions& o, std::ostream& out, std::ostream& err) {
  for (const char* tool : {"sbatch", "squeue"}) {
    if (find_program(tool).empty()) {
      err << "cmasim: error: --backend slurm needs '" << tool
          << "' on PATH (Debian: slurm-client); see docs/scale-out.md\n";
      return 2;
    }
  }
  std::vector<int> tasks = o.tasks ? *o.tasks : incomplete_tasks(job);
  if (tasks.empty()) {
    out << job.kind << ": all " << job.shards << " shards are complete; merging\n";
    return job.merge_here();
  }
  const fs::path dir = fs::path(job.dir) / "slurm";
  std::string array_script, merge_script;
  try {
    array_script = slurm_array_script(job, o);
    merge_script = slurm_merge_script(job, o);
  } catch (const std::invalid_argument& e) {
    err << "cmasim: error: " << e.what() << '\n';
    return 2;
  }
  // The scripts through slurm/'s fd (exclusive .tmp, no link followed); slurm/logs/ for Slurm.
  const std::optional<OutputDir> slurm = backend_dir(job, "slurm", "logs", err);
  if (!slurm) return 2;
  slurm->write_atomically("array.sbatch", array_script);
  slurm->write_atomically("merge.sbatch", merge_script);

  std::string array = format_array_list(tasks);
  if (o.array_limit > 0) array += "%" + std::to_string(o.array_limit);
  std::vector<std::string> argv = {"sbatch", "--parsable", "--array=" + array};
  argv.insert(argv.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  argv.push_back((dir / "array.sbatch").string());
  std::string array_id, merge_id;
  try {
    array_id = submit(argv, err);
    std::vector<std::string> margv = {"sbatch", "--parsable", "--dependency=afterany:" + array_id};
    margv.insert(margv.end(), o.sbatch_args.begin(), o.sbatch_args.end());
    margv.push_back((dir / "merge.sbatch").string());
    merge_id = submit(margv, err);
  } catch (const std::exception& e) {
    if (!array_id.empty())
      err << "cmasim: the array job " << array_id << " was submitted; cancel it with: scancel "
          << array_id << '\n';
    return 1;
  }
  out << job.kind << ": submitted array job " << array_id << " (--array=" << array << ", "
      << tasks.size() << " of " << job.shards << " shards) and merge job " << merge_id
      << " (afterany:" << array_id << ")\n"
      << "  scripts and logs: " << dir.string() << "/\n";
  out.flush();
  if (!o.wait) {
    out << "  follow with: squeue -j " << array_id << "," << merge_id << "\n"
        << "  when they are gone, check (and resubmit what failed) with: " << again_with(job, "")
        << "\n";
    return 0;
  }

  // Follow until both jobs have left the queue.
  std::string last;
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    if (stopping(o.stop)) {
      err << "cmasim: interrupted; the jobs keep running in Slurm (scancel " << array_id << " "
          << merge_id << " stops them); check later with: " << again_with(job, "") << '\n';
      return 130;
    }
    const ProcessResult q =
        run_process({"squeue", "-h", "-j", array_id + "," + merge_id, "-o", "%i %T"});
    // squeue fails ("Invalid job id") once the jobs have been purged from its memory.
    if (!q.ok() || q.out.find_first_not_of(" \n") == std::string::npos) break;
    // Some Slurm versions list ended jobs too, until MinJobAge has passed.
    static const std::set<std::string> kEnded = {
        "COMPLETED", "FAILED",    "CANCELLED", "TIMEOUT",      "NODE_FAIL", "OUT_OF_MEMORY",
        "PREEMPTED", "BOOT_FAIL", "DEADLINE",  "SPECIAL_EXIT", "REVOKED"};
    int pending = 0, running = 0, other = 0;
    std::istringstream lines(q.out);
    std::string id, state;
    while (lines >> id >> state) {
      if (kEnded.count(state)) continue;
      (state == "PENDING" ? pending : state == "RUNNING" ? running : other)++;
    }
    if (pending + running + other == 0) break;
    std::ostringstream now;
    now << "running " << running << ", pending " << pending;
    if (other) now << ", other " << other;
    if (now.str() != last) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out << "  [" << static_cast<long>(s) << " s] " << job.kind << " jobs " << now.str() << "\n";
      out.flush();
      last = now.str();
    }
    for (double waited = 0; waited < o.poll_seconds && !stopping(o.stop); waited += 0.2)
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }

  const std::vector<int> missing = incomplete_tasks(job);
  if (!missing.empty()) {
    const std::string list = format_array_list(missing);
    err << "cmasim: " << missing.size() << " of " << job.shards
        << " array tasks did not complete their shard: --array=" << list << "\n";
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i)
      err << "  log: " << (dir / "logs").string() << "/" << array_id << "_" << missing[i]
          << ".out\n";
    err << "  resubmit only those with: " << again_with(job, "--array=" + list) << "\n";
    return 1;
  }
  out << job.kind << ": all " << job.shards << " shards complete\n";
  return job.merge_here();
}

std::string parallel_job_file(const ShardedJob& job) {
  std::string s;
  for (int k = 1; k <= job.shards; ++k) {
    std::vector<std::string> argv = job.parallel_task_argv;
    argv.insert(argv.end(), {"--shard", std::to_string(k) + "/" + std::to_string(job.shards)});
    for (const std::string& a : argv)
      if (a.find('\0') != std::string::npos)
        throw std::invalid_argument("an argument of the shards' command contains a NUL byte");
    s += "exec " + shell_line(argv);
    s += '\0';
  }
  return s;
}

int run_parallel(const ShardedJob& job, const ParallelOptions& o, std::ostream& out,
                 std::ostream& err) {
  if (find_program("parallel").empty()) {
    err << "cmasim: error: --backend parallel needs GNU parallel on PATH (Debian: parallel)\n";
    return 2;
  }
  if (incomplete_tasks(job).empty()) {
    out << job.kind << ": all " << job.shards << " shards are complete; merging\n";
    return job.merge_here();
  }
  const fs::path dir = fs::path(job.dir) / "parallel";
  std::string jobs;
  try {
    jobs = parallel_job_file(job);
  } catch (const std::invalid_argument& e) {
    err << "cmasim: error: " << e.what() << '\n';
    return 2;
  }
  const std::optional<OutputDir> parallel = backend_dir(job, "parallel", nullptr, err);
  if (!parallel) return 2;  // a planted link: refused
  const OutputDir& parallel_dir = *parallel;
  // GNU parallel writes its joblog itself: a link planted in its place goes first, so it is
  // never written through.
  struct stat st {};
  if (::fstatat(parallel_dir.fd(), "joblog", &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(st.st_mode))
    parallel_dir.remove("joblog");
  const fs::path joblog = dir / "joblog";
  // The job file is kept beside the joblog (what ran, for the user to read) and handed to
  // parallel as its stdin, opened through the folder's fd: its path is never looked up again.
  parallel_dir.write_atomically("jobs", jobs);
  const int jobs_fd = ::openat(parallel_dir.fd(), "jobs", O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (jobs_fd < 0) {
    err << "cmasim: error: cannot open " << parallel_dir.display("jobs") << " again\n";
    return 1;
  }
  std::vector<std::string> argv = {"parallel", "--will-cite", "--halt",
                                   "never",    "--joblog",    joblog.string()};
  // A joblog from an earlier attempt: re-run only the shards that failed there (and, through
  // cmasim's own resume, only the runs they had not finished).
  if (fs::exists(joblog)) argv.push_back("--resume-failed");
  if (o.jobs > 0) argv.insert(argv.end(), {"-j", std::to_string(o.jobs)});
  for (const std::string& h : o.hosts) argv.insert(argv.end(), {"-S", h});
  // No command: each NUL-terminated record read from stdin is one shard's command line.
  argv.insert(argv.end(), {"--null", "--arg-file", "-"});
  argv.insert(argv.end(), o.parallel_args.begin(), o.parallel_args.end());
  out << job.kind << ": running " << job.shards << " shards through GNU parallel (joblog "
      << joblog.string() << ")\n";
  out.flush();
  SpawnOptions spawn;
  spawn.stdin_fd = jobs_fd;
  // The records are quoted for a POSIX shell, whatever the user's login shell is.
  spawn.env = {{"PARALLEL_SHELL", "/bin/sh"}};
  pid_t pid = -1;
  try {
    pid = spawn_process(argv, spawn);
  } catch (const std::exception& e) {
    ::close(jobs_fd);
    err << "cmasim: error: " << e.what() << '\n';
    return 1;
  }
  ::close(jobs_fd);
  const int status = wait_process(pid);
  (void)status;  // its exit status is the number of failed jobs; the shard files say which

  const std::vector<int> missing = incomplete_tasks(job);
  if (!missing.empty()) {
    std::string shards;
    for (int id : missing)
      shards +=
          (shards.empty() ? "" : ", ") + std::to_string(id + 1) + "/" + std::to_string(job.shards);
    err << "cmasim: " << missing.size() << " of " << job.shards
        << " shards did not complete: " << shards << " (parallel job sequence numbers "
        << format_array_list([&] {
             std::vector<int> seq;
             for (int id : missing) seq.push_back(id + 1);
             return seq;
           }())
        << "; see " << joblog.string() << ")\n"
        << "  re-run only those (parallel --resume-failed) with: " << again_with(job, "") << "\n";
    return 1;
  }
  out << job.kind << ": all " << job.shards << " shards complete\n";
  return job.merge_here();
}

}  // namespace cmasim::batch
