#pragma once
// `cmasim sweep SPEC.yaml`: runs every (world, cell of the parameter grid, seed) of a sweep
// spec, each in its own child process and its own directory runs/<hash>/ (the hash of the
// cell, stable across machines), and tabulates them: sweep.csv (one row per run), sweep.md
// (per-metric tables with mean and 95 % confidence interval) and sweep.png (box plots).
// docs/sweep.md describes the spec; docs/scale-out.md the shards, Slurm and GNU parallel.
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmasim/spec/diagnostics.hpp"

namespace cmasim::sweep {

// One run of the plan.
struct RunInfo {
  int index = 0;                    // position in the plan: world, then cell, then seed
  std::string hash;                 // 16 hex digits of SHA-256 of the cell and seed
  std::string world;                // the world file as the spec writes it
  std::vector<std::string> values;  // per parameter column; "" where the cell leaves it alone
  std::uint64_t seed = 0;
};

// A parsed and checked sweep spec, with its plan of runs.
class Sweep {
 public:
  ~Sweep();
  // Parses the spec and the worlds it names, checks every key, path, seed and metric, and
  // builds the plan. Null, with every problem in `diag` (file:line:col), on any error.
  static std::unique_ptr<Sweep> load(const std::string& spec_path, Diagnostics& diag);

  // Loads the world of every run of shard K/N with the world loader, as `cmasim run` would.
  // Each distinct problem is reported once, located in the spec where a swept value caused it
  // (or in the world file), with a note naming the first run it broke. False if any failed.
  bool validate(int shard_index, int shard_count, Diagnostics& diag) const;

  const std::string& spec_path() const;
  int run_count() const;
  RunInfo run(int index) const;  // made when asked for: a sweep may hold 10^6 runs
  const std::vector<std::string>& parameters() const;  // swept key paths, in spec order
  const std::vector<std::string>& metrics() const;
  // Changes whenever any run would simulate something else (spec values, world contents,
  // seeds); comments and key order in the files do not count.
  const std::string& fingerprint() const;
  // The world a run simulates, as YAML (written to runs/<hash>/world.yaml).
  std::string run_world_yaml(int index) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  Sweep();
  std::unique_ptr<Impl> impl_;
};

// The spec or a world changed since the output directory was started.
struct SpecChanged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SweepOptions {
  std::string out_dir;
  int jobs = 0;  // runs at once, each its own process; 0: every core
  int shard_index = 1, shard_count = 1;
  bool force = false;          // a changed spec: keep the runs that are unchanged, run the rest
  bool retry_failed = false;   // run again the runs recorded as failed
  double run_timeout_s = 0.0;  // wall seconds before a run is killed (0: never)
  const std::atomic<bool>* stop = nullptr;  // SIGINT/SIGTERM: stop, keep finished runs
  bool progress = false;                    // a progress line on stderr (TTY only)
};

struct SweepOutcome {
  bool complete = false;  // every run of the shard finished
  int runs = 0;           // in this shard
  int finished = 0;       // of them, run now or before
  int reused = 0;         // of the finished, found finished in the output directory
  int failed = 0;         // finished as crashed, diverged or timed out
};

// Runs shard K/N of the sweep into out_dir. The whole sweep (1/1) also writes sweep.csv,
// sweep.md and sweep.png; a shard writes shards/shard-K-of-N.json, which --merge reads.
// Throws SpecChanged (out_dir holds another sweep and !force) or std::runtime_error (I/O).
SweepOutcome run_sweep(const Sweep& sweep, const SweepOptions& options);

struct MergeOutcome {
  bool complete = false;
  int runs = 0, finished = 0, failed = 0;
  std::vector<std::string>
      missing;            // "3/8": the first 20 shards whose file is missing or unfinished
  int missing_count = 0;  // all of them
};

// Shard files that cannot be merged: every problem found, as `file:line:col: error: ...`
// (what() is the first). Bad input: exit 2.
struct MergeRefused : std::invalid_argument {
  explicit MergeRefused(Diagnostics d);
  Diagnostics diag;
};

// Merges the shard files found in `dirs` (DIR/shards/shard-K-of-N.json, each checked against
// DIR/sweep.json: docs/sweep.md) into out_dir: sweep.csv, sweep.md, sweep.png, and the runs'
// directories when they are elsewhere (only the files a run writes; what is left is reported in
// `warnings`). Throws MergeRefused, before anything is written if a shard file is bad, or
// OutputDirError for an out_dir that cannot be used.
MergeOutcome merge_sweep(const std::vector<std::string>& dirs, const std::string& out_dir,
                         Diagnostics* warnings = nullptr);

// Makes out_dir the home of this sweep (sweep.json). If it holds another sweep: throws
// SpecChanged, or with `force` takes it over, and `whole` (not one shard among several running)
// also removes the other sweep's shard files.
void claim_output(const Sweep& sweep, const std::string& out_dir, bool force, bool whole);

// Whether out_dir holds a complete shard file K/N of the sweep with this fingerprint and
// `runs` runs (the file bounded by that size, never read through a link or from a FIFO).
bool shard_complete(const std::string& out_dir, const std::string& fingerprint, int runs, int k,
                    int n);

// Removes shard files of other sweeps (other fingerprints) from out_dir/shards/.
void remove_stale_shards(const std::string& out_dir, const std::string& fingerprint, int runs);

}  // namespace cmasim::sweep
