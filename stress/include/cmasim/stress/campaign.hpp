#pragma once
// A stress campaign: many trials, J at a time, each in its own child process (a trial that
// crashes or hangs is reported, not fatal), with the report rewritten as trials finish so an
// interrupted campaign keeps what it measured.
#include <atomic>
#include <string>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/stress/report.hpp"
#include "cmasim/stress/trial_generator.hpp"

namespace cmasim::stress {

struct CampaignOptions {
  CampaignInfo info;                     // mode, seed, trials, shard, limits
  std::vector<std::string> world_files;  // mode "replay": the worlds to check, in order
  GeneratorRanges ranges;
  int jobs = 0;         // trials at once; 0: every core
  std::string out_dir;  // report.json, report.md, fail_<seed>.yaml
  // The output folder, already open (a shard's OUT/shards/shard-K-of-N/ is opened folder by
  // folder, never through a link); if not valid(), out_dir is opened (empty: no files).
  OutputDir out;
  double trial_timeout_s = 600.0;           // wall time after which a trial is killed (a hang)
  const std::atomic<bool>* stop = nullptr;  // SIGINT/SIGTERM: stop, keep finished trials
  bool progress = false;                    // progress bar with ETA on stderr (TTY only)
};

// Runs the campaign. Throws std::runtime_error on I/O errors.
Report run_campaign(const CampaignOptions& options);

// Writes report.json and report.md into `dir` atomically.
void write_report(const OutputDir& dir, const Report& report);

// Writes DIR/fail_<seed>.yaml for a failing generated trial: the trial's world file with the
// violations as comments, plus the meshes it references, so `cmasim run` reproduces it there.
void write_fail_file(const OutputDir& dir, const CampaignOptions& options,
                     const TrialResult& result);

}  // namespace cmasim::stress
