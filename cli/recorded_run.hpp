#pragma once
// `cmasim run` (with or without --frames/--video) and `cmasim render` both come here: one signal
// handler (SIGINT, SIGTERM, SIGHUP), then the one code path of every run that records results,
// shared with the Python module (job/run_job.hpp), then a short report and the exit code (a
// recorder that failed: the run stopped, recording_failed, exit 1).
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
  bool paths = true;        // paths.png and flight.png
  // run.mcap and tum/, also when the world's record section asks for them.
  bool mcap = false;
  std::string mcap_compression;  // none, zstd, lz4; empty: record.mcap_compression
  bool tum = false;
  bool depth = false;       // every sensor's depth frames (world with `sensors:`)
  bool space_check = true;  // refuse outputs projected past the free space (--no-space-check)
};

// Runs `spec` into `req.out`; prints a short report and returns the exit code.
int run_and_record(const WorldSpec& spec, const RecordRequest& req);

}  // namespace cmasim::cli
