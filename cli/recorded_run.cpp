#include "recorded_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cmasim/outdir/output_dir.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "job/run_job.hpp"

namespace cmasim::cli {
namespace {

// An output folder that cannot be used is bad input (exit 2); any other failure is exit 1.
int report_error(const std::exception& e) {
  std::cerr << "cmasim: error: " << e.what() << '\n';
  return dynamic_cast<const OutputDirError*>(&e) != nullptr ? kExitBadInput : kExitFailure;
}

// `v` to `digits` significant figures in plain notation, never with an exponent: 25.9208 -> "25.9",
// 0.680663 -> "0.68", 38.08 -> "38", 1234.5 -> "1200". A report read by people, not parsed:
// summary.json has the full numbers.
std::string significant(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);  // rounded once, here
  const double r = std::strtod(buf, nullptr);
  if (r == 0.0) return "0";
  const int whole = static_cast<int>(std::floor(std::log10(std::fabs(r)))) + 1;
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(digits - whole, 0, 9), r);
  return buf;
}

}  // namespace

int run_and_record(const WorldSpec& spec, const RecordRequest& req) {
  RunJobOptions job;
  job.out = req.out;
  job.force = req.force;
  job.frames = req.render && req.format == render::FrameFormat::Png;
  job.video = req.render && req.format == render::FrameFormat::Video;
  job.cameras = req.cameras;
  job.width = req.width;
  job.height = req.height;
  job.fps = req.fps;
  job.trails = req.trails;
  job.time_stamp = req.time_stamp;
  job.paths = req.paths;
  job.mcap = req.mcap;
  if (req.mcap_compression == "none") job.mcap_compression = McapCompressionKind::None;
  if (req.mcap_compression == "zstd") job.mcap_compression = McapCompressionKind::Zstd;
  if (req.mcap_compression == "lz4") job.mcap_compression = McapCompressionKind::Lz4;
  job.tum = req.tum;
  job.depth = req.depth;
  job.space_check = req.space_check;
  job.progress = true;
  job.stop = &install_stop_handlers();

  RunJobResult jr;
  try {
    jr = run_job(spec, job);
  } catch (const RunSetupError& e) {
    std::cerr << "cmasim: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    return report_error(e);
  }
  const RunResult& r = jr.run;

  // A short report; the details are in summary.json.
  std::cout << spec.name << ": " << significant(r.sim_time, 3) << " s simulated in "
            << significant(r.wall_time, 2) << " s, "
            << significant(r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0, 2) << "x real time, "
            << r.steps << " steps";
  if (jr.rendered)
    std::cout << ", " << jr.frames << " frames of " << jr.frame_width << "x" << jr.frame_height
              << " per camera";
  std::cout << '\n';
  for (const CommunityResult& c : r.communities) {
    std::cout << "  community " << c.name << ": " << (c.success ? "all reached" : "not all reached")
              << ", drone-obstacle contacts " << c.drone_obstacle_contacts
              << ", drone-drone contacts " << c.drone_drone_contacts << ", drone-arena contacts "
              << c.drone_arena_contacts << '\n';
  }
  if (!jr.perception_report.empty()) std::cout << "  " << jr.perception_report << '\n';
  for (const std::string& o : jr.outputs) std::cout << "  " << o << '\n';
  std::cout << "  results in " << req.out << "/\n";
  switch (r.outcome) {
    case RunOutcome::Completed:
      return kExitOk;
    case RunOutcome::Interrupted:
      std::cerr << "cmasim: interrupted at t = " << r.sim_time
                << " s; results so far kept (summary marked incomplete)\n";
      return kExitInterrupted;
    case RunOutcome::Diverged:
      std::cerr << "cmasim: error: " << r.failure << '\n';
      return kExitFailure;
    case RunOutcome::RecordingFailed:
      std::cerr << "cmasim: error: recording failed: " << r.failure
                << "\ncmasim: what was written keeps its .partial name; see docs/output.md\n";
      return kExitFailure;
  }
  return kExitFailure;
}

}  // namespace cmasim::cli
