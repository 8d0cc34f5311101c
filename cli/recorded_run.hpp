#pragma once
// The one code path of every run that records results: `cmasim run` (with or without
// --frames/--video) and `cmasim render` both come here. One output guard (--force), one signal
// handler (SIGINT, SIGTERM, SIGHUP), one set of summary keys, one behaviour when a recorder
// fails (the run stops, the outcome is recording_failed, exit 1). Beside the CSV files and
// summary.json it writes scene.json (for cmasim view), paths.png, and run.mcap and tum/ when asked.
#include <string>
#include <vector>

#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::cli {

struct RecordRequest {
  std::string out;  // output folder
  bool force = false;
  bool render = false;  // frames (PNG) or video (MP4) per camera
  render::FrameFormat format = render::FrameFormat::Png;
  std::vector<std::string> cameras{"overview"};
  int width = 0;     // 0: the world's render.width
  int height = 0;    // 0: render.height
  double fps = 0.0;  // 0: render.fps
  bool trails = true;
  bool time_stamp = false;  // "t = 12.40 s" on every frame
  bool paths = true;        // paths.png
  // run.mcap and tum/, also when the world's record section asks for them.
  bool mcap = false;
  std::string mcap_compression;  // none, zstd, lz4; empty: record.mcap_compression
  bool tum = false;
};

// Runs `spec` into `req.out`; prints a short report and returns the exit code.
int run_and_record(const WorldSpec& spec, const RecordRequest& req);

}  // namespace cmasim::cli
