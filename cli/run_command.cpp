// cmasim run [WORLD]: runs a world (default: the embedded default world) and writes its results.
#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <iostream>

#include "cmasim/engine/run.hpp"
#include "cmasim/render/flight_plot.hpp"
#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/paths_plot.hpp"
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
    render::PathRecorder paths;
    options.observers.push_back(&paths);
    FlightSeries flight;
    options.observers.push_back(&flight);
    try {
      if (args->frames || args->video) {
        render::FrameRecorderOptions fo;
        fo.out_dir = out;
        fo.format = args->video ? render::FrameFormat::Video : render::FrameFormat::Png;
        if (!args->cameras.empty()) fo.cameras = args->cameras;
        std::filesystem::create_directories(out);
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
      render::write_flight_plot(out + "/flight.png", *spec, flight);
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
