#pragma once
// run_job: the one code path of every run that records results, once the world is loaded:
// `cmasim run` (with or without --frames/--video), `cmasim render` (cli/recorded_run.hpp prints
// and maps the outcome to an exit code) and the Python module's cmasim.run. One output guard
// (--force), one set of summary keys, one behaviour when a recorder fails (the run stops, the
// outcome is recording_failed). Beside the CSV files and summary.json it writes scene.json (for
// cmasim view), paths.png and flight.png, run.mcap and tum/ when asked, and, for a world with
// `sensors:`, perception.csv and (asked) depth/ from the perception layer, which also gives the
// `obstacles: perceived` communities their obstacles; all through one OutputDir (no link inside the
// folder is followed, nothing is written outside it).
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmasim/recording/run.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

struct RunJobOptions {
  std::string out;                   // the output folder, created if missing
  bool force = false;                // replace an earlier run's results (else RunSetupError)
  bool frames = false;               // PNG frames to out/frames/<camera>/ at the frame rate
  bool video = false;                // out/<camera>.mp4 through ffmpeg (not with frames)
  std::vector<std::string> cameras;  // for frames/video; empty: overview
  int width = 0;                     // 0: the world's render.width
  int height = 0;                    // 0: render.height
  double fps = 0.0;                  // 0: render.fps
  bool trails = true;
  bool time_stamp = false;  // the simulated time on rendered frames
  bool paths = true;        // paths.png and flight.png
  bool mcap = false;        // also run.mcap (or when the world's record.mcap says so)
  std::optional<McapCompressionKind> mcap_compression;  // overrides record.mcap_compression
  bool tum = false;                                     // also tum/*.txt (or record.tum)
  bool depth = false;     // every sensor's frames to out/depth/<sensor>/NNNNNN.png (16-bit mm)
  bool progress = false;  // a progress line on stderr (on a terminal)
  // Refuse (RunSetupError) a run whose projected outputs exceed the free space of `out`'s file
  // system (output_estimate.hpp). Off: only the fixed limit of 1 TB holds (--no-space-check).
  bool space_check = true;
  const std::atomic<bool>* stop = nullptr;  // polled every tick
  ExternalPlanner* external_planner = nullptr;
  std::vector<SimInspector*> inspectors;
};

// A problem found before anything ran (an unusable output folder, results there without
// force, an unknown camera, no ffmpeg, outputs projected past the limit or the free space): the
// command line's bad input (exit 2).
class RunSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunJobResult {
  RunResult run;
  std::string render_error;  // set when rendering frames failed during the run
  bool rendered = false;     // frames or video were asked for
  std::int64_t frames = 0;   // frames rendered per camera
  int frame_width = 0, frame_height = 0;
  std::vector<std::string> outputs;  // the frame folders or videos written
  // A world with sensors: one line on what they saw (frames, detection rate, false blobs, p95
  // position error); empty otherwise.
  std::string perception_report;
};

// True if `dir` holds an earlier run's results (then overwriting them needs force).
bool holds_run_results(const std::string& dir);

// Throws RunSetupError before the run; during it, whatever run_world throws.
RunJobResult run_job(const WorldSpec& spec, const RunJobOptions& options);

}  // namespace cmasim
