#pragma once
// run_job: what `cmasim run` does once the world is loaded, shared by the command line and the
// Python module (cmasim.run): the output directory with scene.json, the recorded run
// (trajectory, obstacles, events, summary), the optional MCAP/TUM exports and rendered frames or
// videos, and paths.png.
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

struct RunJobOptions {
  std::string out;                   // the output directory, created if missing
  bool frames = false;               // PNG frames to out/frames/<camera>/ at render.fps
  bool video = false;                // out/<camera>.mp4 through ffmpeg (not with frames)
  std::vector<std::string> cameras;  // for frames/video; empty: overview
  bool mcap = false;                 // also run.mcap (or when the world's record.mcap says so)
  std::optional<McapCompressionKind> mcap_compression;  // overrides record.mcap_compression
  bool tum = false;                                     // also tum/*.txt (or record.tum)
  bool time_stamp = false;                              // the simulated time on rendered frames
  bool progress = false;                                // a progress line on stderr (on a terminal)
  const std::atomic<bool>* stop = nullptr;              // polled every tick
  ExternalPlanner* external_planner = nullptr;
  std::vector<SimInspector*> inspectors;
};

// A problem found before anything ran (unwritable directory, unknown camera, no ffmpeg): the
// command line's bad input.
class RunSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunJobResult {
  RunResult run;
  std::string render_error;  // set when rendering frames failed during the run
};

// True if `dir` holds an earlier run's results (then overwriting them needs --force).
bool holds_run_results(const std::string& dir);

// Throws RunSetupError before the run; during it, whatever run_world throws.
RunJobResult run_job(const WorldSpec& spec, const RunJobOptions& options);

}  // namespace cmasim
