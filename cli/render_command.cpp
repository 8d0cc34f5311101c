// cmasim render [WORLD]: runs a world like `cmasim run` and renders it while it runs: frames per
// camera (PNG files or an MP4 through ffmpeg) and a top-down plot of every drone's path.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cmasim/recording/flight_series.hpp"
#include "cmasim/recording/run.hpp"
#include "cmasim/render/flight_plot.hpp"
#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/paths_plot.hpp"
#include "cmasim/render/render_error.hpp"
#include "commands.hpp"
#include "render_still.hpp"
#include "world_input.hpp"

namespace cmasim::cli {
namespace {

std::atomic<bool> g_render_stop{false};
std::atomic<bool> g_render_interrupted{false};

extern "C" void on_render_signal(int) {
  // The first signal stops the run cleanly (videos are finalised); a second one kills it.
  g_render_interrupted.store(true);
  g_render_stop.store(true);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

// Stops the run when recording failed (disk full, ffmpeg died): there is no point going on.
class StopOnRecorderFailure : public SimObserver {
 public:
  explicit StopOnRecorderFailure(const render::FrameRecorder& rec) : rec_(rec) {}
  void on_step(const WorldSpec&, const SimState&) override {
    if (rec_.failed()) g_render_stop.store(true);
  }

 private:
  const render::FrameRecorder& rec_;
};

struct RenderArgs {
  std::string world;
  std::string out;
  std::vector<std::string> cameras{"overview"};
  std::string format = "png";
  int width = 0;
  int height = 0;
  double fps = 0.0;
  double duration = 0.0;
  std::uint64_t seed = 0;
  bool no_paths = false;
  bool no_trails = false;
  double at = -1.0;  // >= 0: render one still at this simulated time
};

}  // namespace

void register_render_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Run a world and render it: frames or video per camera, and paths.png");
  auto args = std::make_shared<RenderArgs>();
  cmd->add_option("world", args->world, "World file (YAML); omit for the default world");
  cmd->add_option("--out", args->out, "Output directory (default: out/<world name>-render/)");
  cmd->add_option("--camera,-c", args->cameras,
                  "Camera(s): overview, top, follow, follow:<community>, or a camera of the "
                  "world file (repeatable; default: overview)");
  cmd->add_option("--format", args->format, "png (frames/<camera>/NNNNNN.png) or mp4 (ffmpeg)")
      ->check(CLI::IsMember({"png", "mp4"}));
  cmd->add_option("--width", args->width, "Frame width [px] (default: the world's render.width)")
      ->check(CLI::Range(2, 8192));
  cmd->add_option("--height", args->height, "Frame height [px] (default: render.height)")
      ->check(CLI::Range(2, 8192));
  cmd->add_option("--fps", args->fps, "Frames per simulated second (default: render.fps)")
      ->check(CLI::Range(0.01, 1000.0));
  auto* duration =
      cmd->add_option("--duration", args->duration, "Simulated seconds (overrides the file)")
          ->check(CLI::PositiveNumber);
  auto* seed = cmd->add_option("--seed", args->seed, "Random seed (overrides the file)");
  cmd->add_flag("--no-paths", args->no_paths, "Do not write paths.png and flight.png");
  cmd->add_flag("--no-trails", args->no_trails, "Do not draw trails behind the drones");
  auto* at = cmd->add_option("--at", args->at,
                             "Render one still at this simulated time [s] to --out FILE.png "
                             "(first --camera; default still.png)")
                 ->check(CLI::NonNegativeNumber);
  cmd->callback([args, duration, seed, at, &exit_code] {
    LoadOptions load;
    if (duration->count() > 0) load.duration = args->duration;
    if (seed->count() > 0) load.seed = args->seed;
    const auto spec = load_world_for_cli(args->world, load);
    if (!spec) {
      exit_code = kExitBadInput;
      return;
    }
    if (at->count() > 0) {
      exit_code = render_still(*spec, args->at, args->cameras.front(),
                               args->width > 0 ? args->width : spec->render.width,
                               args->height > 0 ? args->height : spec->render.height,
                               args->out.empty() ? std::string("still.png") : args->out);
      return;
    }
    const std::string out = args->out.empty() ? "out/" + spec->name + "-render" : args->out;

    render::FrameRecorderOptions fo;
    fo.out_dir = out;
    fo.cameras = args->cameras;
    fo.format = args->format == "mp4" ? render::FrameFormat::Video : render::FrameFormat::Png;
    fo.width = args->width;
    fo.height = args->height;
    fo.fps = args->fps;
    fo.render.trails = !args->no_trails;
    std::unique_ptr<render::FrameRecorder> frames;
    try {
      frames = std::make_unique<render::FrameRecorder>(*spec, fo);
    } catch (const render::RenderError& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitBadInput;
      return;
    }
    render::PathRecorder paths;
    FlightSeries flight;
    StopOnRecorderFailure watchdog(*frames);

    RunOptions options;
    options.out_dir = out;
    options.stop = &g_render_stop;
    options.progress = true;
    options.observers = {frames.get(), &paths, &flight, &watchdog};
    const render::FrameRecorder* fr = frames.get();
    options.summary_numbers.emplace_back("frames_rendered",
                                         [fr] { return static_cast<double>(fr->frame_count()); });
    std::signal(SIGINT, on_render_signal);
    std::signal(SIGTERM, on_render_signal);
    RunResult r;
    try {
      r = run_world(*spec, options);
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitFailure;
      return;
    }

    bool ok = true;
    if (frames->failed()) {
      std::cerr << "cmasim: error: rendering failed: " << frames->error() << '\n';
      ok = false;
    }
    if (!args->no_paths) {
      try {
        render::write_paths_plot((std::filesystem::path(out) / "paths.png").string(), *spec, paths);
        render::write_flight_plot((std::filesystem::path(out) / "flight.png").string(), *spec,
                                  flight.trace());
      } catch (const render::RenderError& e) {
        std::cerr << "cmasim: error: " << e.what() << '\n';
        ok = false;
      }
    }
    std::cout << spec->name << ": " << r.sim_time << " s simulated, " << frames->frame_count()
              << " frames of " << frames->width() << "x" << frames->height() << " per camera in "
              << r.wall_time << " s\n";
    for (const std::string& o : frames->outputs()) std::cout << "  " << o << '\n';
    if (!args->no_paths)
      std::cout << "  " << (std::filesystem::path(out) / "paths.png").string() << '\n'
                << "  " << (std::filesystem::path(out) / "flight.png").string() << '\n';
    if (!ok) {
      exit_code = kExitFailure;
    } else if (g_render_interrupted.load() || r.outcome == RunOutcome::Interrupted) {
      std::cerr << "cmasim: interrupted; frames so far kept\n";
      exit_code = kExitInterrupted;
    } else if (r.outcome == RunOutcome::Diverged) {
      std::cerr << "cmasim: error: " << r.failure << '\n';
      exit_code = kExitFailure;
    } else {
      exit_code = kExitOk;
    }
  });
}

}  // namespace cmasim::cli
