// cmasim run [WORLD]: runs a world (default: the embedded default world) and writes its results.
#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <iostream>

#include "cmasim/export/mcap_exporter.hpp"
#include "cmasim/export/scene_file.hpp"
#include "cmasim/export/tum_exporter.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/paths_plot.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "world_input.hpp"

namespace cmasim::cli {
namespace {

struct RunArgs {
  std::string world;
  std::string out;
  double duration = 0.0;
  std::uint64_t seed = 0;
  bool force = false;
  bool frames = false;
  bool video = false;
  std::vector<std::string> cameras;
  bool mcap = false;
  std::string mcap_compression;
  bool tum = false;
  bool time_stamp = false;
};

}  // namespace

void register_run_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd =
      app.add_subcommand("run", "Run a world file (default: the embedded default world)");
  auto args = std::make_shared<RunArgs>();
  cmd->add_option("world", args->world, "World file (YAML); omit for the default world");
  cmd->add_option("--out", args->out, "Output directory (default: out/<world name>/)");
  auto* duration =
      cmd->add_option("--duration", args->duration, "Simulated seconds (overrides the file)")
          ->check(CLI::PositiveNumber);
  auto* seed = cmd->add_option("--seed", args->seed, "Random seed (overrides the file)");
  cmd->add_flag("--force", args->force, "Overwrite results already in the output directory");
  auto* frames = cmd->add_flag("--frames", args->frames,
                               "Render PNG frames to DIR/frames/<camera>/ at render.fps");
  cmd->add_flag("--video", args->video, "Render DIR/<camera>.mp4 through ffmpeg at render.fps")
      ->excludes(frames);
  cmd->add_option("--camera", args->cameras,
                  "Camera(s) for --frames/--video: overview, top, follow[:community], or a "
                  "camera of the world file (default: overview)");
  cmd->add_flag("--mcap", args->mcap,
                "Also write DIR/run.mcap for Foxglove (as record.mcap: true)");
  cmd->add_option("--mcap-compression", args->mcap_compression,
                  "Chunk compression of run.mcap (as record.mcap_compression)")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}));
  cmd->add_flag("--tum", args->tum,
                "Also write DIR/tum/<community>_<id>.txt for evo (as record.tum: true)");
  cmd->add_flag("--time-stamp", args->time_stamp, "Draw the simulated time on rendered frames");
  cmd->callback([args, duration, seed, &exit_code] {
    LoadOptions load;
    if (duration->count() > 0) load.duration = args->duration;
    if (seed->count() > 0) load.seed = args->seed;
    const auto spec = load_world_for_cli(args->world, load);
    if (!spec) {
      exit_code = kExitBadInput;
      return;
    }
    const std::string out = args->out.empty() ? "out/" + spec->name : args->out;
    if (holds_results(out, {"summary.json", "trajectory.csv", "trajectory.csv.partial"}) &&
        !args->force) {
      std::cerr << "cmasim: error: '" << out
                << "' already holds results; pass --force to overwrite them\n";
      exit_code = kExitBadInput;
      return;
    }

    RunOptions options;
    options.out_dir = out;
    options.progress = true;

    // Rendering observes the run; it never changes what is simulated.
    std::unique_ptr<render::FrameRecorder> frame_recorder;
    std::unique_ptr<exports::McapExporter> mcap;
    std::unique_ptr<exports::TumExporter> tum;
    render::PathRecorder paths;
    options.observers.push_back(&paths);
    try {
      std::filesystem::create_directories(out);
      // What the replay page (cmasim view) needs beside the CSV files: shapes, names, colours.
      exports::write_scene_file(out, *spec);
      const std::vector<std::string> cameras =
          args->cameras.empty() ? std::vector<std::string>{"overview"} : args->cameras;
      const bool want_mcap = args->mcap || spec->record.mcap;
      if (want_mcap) {
        exports::McapExportOptions mo;
        McapCompressionKind kind = spec->record.mcap_compression;
        if (args->mcap_compression == "none") kind = McapCompressionKind::None;
        if (args->mcap_compression == "zstd") kind = McapCompressionKind::Zstd;
        if (args->mcap_compression == "lz4") kind = McapCompressionKind::Lz4;
        mo.compression = kind == McapCompressionKind::None  ? exports::McapCompression::None
                         : kind == McapCompressionKind::Lz4 ? exports::McapCompression::Lz4
                                                            : exports::McapCompression::Zstd;
        if (args->frames || args->video) mo.cameras = cameras;
        mcap = std::make_unique<exports::McapExporter>(*spec, out, mo);
        options.sinks.push_back(mcap.get());
      }
      if (args->tum || spec->record.tum) {
        tum = std::make_unique<exports::TumExporter>(*spec, out);
        options.sinks.push_back(tum.get());
      }
      if (args->frames || args->video) {
        render::FrameRecorderOptions fo;
        fo.out_dir = out;
        fo.format = args->video ? render::FrameFormat::Video : render::FrameFormat::Png;
        fo.cameras = cameras;
        fo.time_stamp = args->time_stamp;
        if (mcap) {
          exports::McapExporter* m = mcap.get();
          fo.tap = [m](int c, double t, const render::RgbaImage& frame) {
            m->add_image(c, t, render::encode_png(frame.width, frame.height, frame.rgba.data(), 1));
          };
        }
        frame_recorder = std::make_unique<render::FrameRecorder>(*spec, fo);
        options.observers.push_back(frame_recorder.get());
      }
      const render::FrameRecorder* fr = frame_recorder.get();
      options.summary_numbers.push_back(
          {"frames", [fr] { return fr ? static_cast<double>(fr->frame_count()) : 0.0; }});
      const double fps = spec->render.fps;
      options.summary_numbers.push_back({"render_fps", [fps] { return fps; }});
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitBadInput;
      return;
    }
    const std::atomic<bool>& stop = install_stop_handlers();
    options.stop = &stop;
    RunResult r;
    try {
      r = run_world(*spec, options);
      render::write_paths_plot(out + "/paths.png", *spec, paths);
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitFailure;
      return;
    }
    if (frame_recorder && frame_recorder->failed()) {
      std::cerr << "cmasim: error: rendering failed: " << frame_recorder->error() << '\n';
      exit_code = kExitFailure;
      return;
    }

    // A short report; the details are in summary.json.
    std::cout << spec->name << ": " << r.sim_time << " s simulated in " << r.wall_time << " s ("
              << (r.wall_time > 0 ? r.sim_time / r.wall_time : 0.0) << "x real time), " << r.steps
              << " steps\n";
    for (const CommunityResult& c : r.communities) {
      std::cout << "  community " << c.name << ": "
                << (c.success ? "all reached" : "not all reached") << ", drone-obstacle contacts "
                << c.drone_obstacle_contacts << ", drone-drone contacts " << c.drone_drone_contacts
                << '\n';
    }
    std::cout << "  results in " << out << "/\n";
    switch (r.outcome) {
      case RunOutcome::Completed:
        exit_code = kExitOk;
        break;
      case RunOutcome::Interrupted:
        std::cerr << "cmasim: interrupted; results so far kept (summary marked incomplete)\n";
        exit_code = kExitInterrupted;
        break;
      case RunOutcome::Diverged:
        std::cerr << "cmasim: error: " << r.failure << '\n';
        exit_code = kExitFailure;
        break;
    }
  });
}

}  // namespace cmasim::cli
