#include "recorded_run.hpp"

#include <iostream>
#include <memory>

#include "cmasim/export/mcap_exporter.hpp"
#include "cmasim/export/scene_file.hpp"
#include "cmasim/export/tum_exporter.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/render/paths_plot.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "commands.hpp"
#include "interrupt.hpp"

namespace cmasim::cli {
namespace {

// What an earlier run leaves in its folder; any of them needs --force to be replaced.
bool holds_results(const OutputDir& dir) {
  for (const char* f : {"summary.json", "trajectory.csv", "trajectory.csv.partial", "paths.png",
                        "frames", "scene.json", "run.mcap", "run.mcap.partial", "tum"})
    if (dir.exists(f)) return true;
  return false;
}

// An output folder that cannot be used is bad input (exit 2); any other failure is exit 1.
int report_error(const std::exception& e) {
  std::cerr << "cmasim: error: " << e.what() << '\n';
  return dynamic_cast<const OutputDirError*>(&e) != nullptr ? kExitBadInput : kExitFailure;
}

}  // namespace

int run_and_record(const WorldSpec& spec, const RecordRequest& req) {
  OutputDir out;
  try {
    out = OutputDir::open(req.out);
  } catch (const std::exception& e) {
    std::cerr << "cmasim: error: " << e.what() << '\n';
    return kExitBadInput;
  }
  if (!req.force && holds_results(out)) {
    std::cerr << "cmasim: error: '" << req.out
              << "' already holds results; pass --force to overwrite them\n";
    return kExitBadInput;
  }

  if (req.force) {
    // Nothing of an earlier run may sit beside this one's results: frames of every camera,
    // videos and their logs, run.mcap and tum/ go (run_world removes the CSV files and the
    // summary itself).
    try {
      if (out.exists("frames")) {
        const OutputDir frames_dir = out.subdir("frames");
        for (const std::string& cam : frames_dir.list()) {
          frames_dir.clear_subdir(cam, ".png");
          frames_dir.clear_subdir(cam, ".png.tmp");
        }
      }
      for (const char* suffix : {".mp4", ".mp4.partial", ".ffmpeg.log"}) out.clear(suffix);
      for (const char* f : {"run.mcap", "run.mcap.partial"}) out.remove(f);
      for (const char* suffix : {".txt", ".txt.partial"}) out.clear_subdir("tum", suffix);
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      return kExitBadInput;
    }
  }

  RunOptions options;
  options.out = out;
  options.progress = true;
  // Rendering and the exports observe the run; they never change what is simulated.
  std::unique_ptr<render::FrameRecorder> frames;
  std::unique_ptr<exports::McapExporter> mcap;
  std::unique_ptr<exports::TumExporter> tum;
  render::PathRecorder paths;
  options.observers.push_back(&paths);
  try {
    // What the replay page (cmasim view) needs beside the CSV files: shapes, names, colours.
    exports::write_scene_file(out, spec);
    if (req.mcap || spec.record.mcap) {
      exports::McapExportOptions mo;
      McapCompressionKind kind = spec.record.mcap_compression;
      if (req.mcap_compression == "none") kind = McapCompressionKind::None;
      if (req.mcap_compression == "zstd") kind = McapCompressionKind::Zstd;
      if (req.mcap_compression == "lz4") kind = McapCompressionKind::Lz4;
      mo.compression = kind == McapCompressionKind::None  ? exports::McapCompression::None
                       : kind == McapCompressionKind::Lz4 ? exports::McapCompression::Lz4
                                                          : exports::McapCompression::Zstd;
      if (req.render) mo.cameras = req.cameras;
      mcap = std::make_unique<exports::McapExporter>(spec, out, mo);
      options.sinks.push_back(mcap.get());
    }
    if (req.tum || spec.record.tum) {
      tum = std::make_unique<exports::TumExporter>(spec, out);
      options.sinks.push_back(tum.get());
    }
  } catch (const std::exception& e) {
    return report_error(e);
  }
  if (req.render) {
    render::FrameRecorderOptions fo;
    fo.out = out;
    fo.out_dir = req.out;
    fo.format = req.format;
    fo.cameras = req.cameras;
    fo.width = req.width;
    fo.height = req.height;
    fo.fps = req.fps;
    fo.render.trails = req.trails;
    fo.time_stamp = req.time_stamp;
    if (mcap) {
      exports::McapExporter* m = mcap.get();
      fo.tap = [m](int c, double t, const render::RgbaImage& frame) {
        m->add_image(c, t, render::encode_png(frame.width, frame.height, frame.rgba.data(), 1));
      };
    }
    try {
      frames = std::make_unique<render::FrameRecorder>(spec, fo);
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      return kExitBadInput;
    }
    options.observers.push_back(frames.get());
    const render::FrameRecorder* fr = frames.get();
    options.summary_integers.emplace_back("frames", [fr] { return fr->frame_count(); });
    options.summary_integers.emplace_back("frame_width", [fr] { return fr->width(); });
    options.summary_integers.emplace_back("frame_height", [fr] { return fr->height(); });
    const double fps = req.fps > 0.0 ? req.fps : spec.render.fps;
    options.summary_numbers.emplace_back("render_fps", [fps] { return fps; });
    // A recorder that failed (disk full, ffmpeg died) stops the run: the outcome says so.
    options.recording_error = [fr]() -> std::string {
      return fr->failed() ? "rendering failed: " + fr->error() : std::string();
    };
  }
  if (req.paths) {
    options.finishers.emplace_back([&]() -> std::string {
      try {
        const render::RgbaImage plot = render::draw_paths_plot(spec, paths);
        render::write_png(out, "paths.png", plot.width, plot.height, plot.rgba.data(), 6);
      } catch (const std::exception& e) {
        return e.what();
      }
      return {};
    });
  }
  options.stop = &install_stop_handlers();

  RunResult r;
  try {
    r = run_world(spec, options);
  } catch (const std::exception& e) {
    return report_error(e);
  }

  // A short report; the details are in summary.json.
  std::cout << spec.name << ": " << r.sim_time << " s simulated in " << r.wall_time << " s ("
            << (r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0) << "x real time), " << r.steps
            << " steps";
  if (frames)
    std::cout << ", " << frames->frame_count() << " frames of " << frames->width() << "x"
              << frames->height() << " per camera";
  std::cout << '\n';
  for (const CommunityResult& c : r.communities) {
    std::cout << "  community " << c.name << ": " << (c.success ? "all reached" : "not all reached")
              << ", drone-obstacle contacts " << c.drone_obstacle_contacts
              << ", drone-drone contacts " << c.drone_drone_contacts << '\n';
  }
  if (frames)
    for (const std::string& o : frames->outputs()) std::cout << "  " << o << '\n';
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
