// cmasim render [WORLD]: runs a world like `cmasim run` and renders it while it runs: frames per
// camera (PNG files or an MP4 through ffmpeg) and a top-down plot of every drone's path. The run
// itself goes through the same path as `cmasim run --frames/--video` (recorded_run.hpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "arg_checks.hpp"
#include "commands.hpp"
#include "recorded_run.hpp"
#include "render_still.hpp"
#include "world_input.hpp"

namespace cmasim::cli {
namespace {

struct RenderArgs {
  std::string world;
  std::string out;
  std::vector<std::string> cameras{"overview"};
  std::string format = "png";
  int width = 0;
  int height = 0;
  double fps = 0.0;
  double duration = 0.0;
  std::string seed;
  bool force = false;
  bool no_paths = false;
  bool no_trails = false;
  bool no_space_check = false;
  double at = -1.0;  // >= 0: render one still at this simulated time
};

}  // namespace

void register_render_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Run a world and render it: frames or video per camera, and paths.png");
  auto args = std::make_shared<RenderArgs>();
  auto* world =
      cmd->add_option("world", args->world, "World file (YAML); omit for the default world");
  cmd->add_option("--out", args->out, "Output directory (default: out/<world name>-render/)");
  cmd->add_option("--camera,-c", args->cameras,
                  "Camera(s): overview, top, follow, follow:<community>, or a camera of the "
                  "world file (repeatable; default: overview)");
  cmd->add_option("--format", args->format, "png (frames/<camera>/NNNNNN.png) or mp4 (ffmpeg)")
      ->check(CLI::IsMember({"png", "mp4"}));
  // The same bounds as render.width/height/fps in a world file.
  cmd->add_option("--width", args->width, "Frame width [px] (default: the world's render.width)")
      ->check(integer_in(16, 8192));
  cmd->add_option("--height", args->height, "Frame height [px] (default: render.height)")
      ->check(integer_in(16, 8192));
  cmd->add_option("--fps", args->fps, "Frames per simulated second (default: render.fps)")
      ->check(number_in(0.0, 1000.0, true, "Hz"));
  auto* duration =
      cmd->add_option("--duration", args->duration, "Simulated seconds (overrides the file)")
          ->check(number_in(0.0, 1e9, true, "s"));
  auto* seed = add_seed_option(cmd, args->seed, "Random seed (overrides the file)");
  cmd->add_flag("--force", args->force, "Overwrite results already in the output directory");
  cmd->add_flag("--no-paths", args->no_paths, "Do not write paths.png and flight.png");
  cmd->add_flag("--no-trails", args->no_trails, "Do not draw trails behind the drones");
  cmd->add_flag("--no-space-check", args->no_space_check,
                "Run even if the projected outputs exceed the free space of --out's file system");
  auto* at =
      cmd->add_option(
             "--at", args->at,
             "Render one still at this simulated time [s] to --out FILE.png "
             "(first --camera; default out/<world name>-render/still.png); at most the run's "
             "duration")
          ->check(number_in(0.0, 1e9, false, "s"));
  cmd->callback([args, world, duration, seed, at, &exit_code] {
    if (!world_argument_ok(world, args->world)) {
      exit_code = kExitBadInput;
      return;
    }
    const LoadOptions load = load_options(duration, args->duration, seed, args->seed);
    const auto spec = load_world_for_cli(args->world, load);
    if (!spec) {
      exit_code = kExitBadInput;
      return;
    }
    if (at->count() > 0) {
      if (args->at > spec->duration) {
        std::cerr << "cmasim: error: --at " << args->at << " s is past the run's duration of "
                  << spec->duration << " s (pass --duration to run longer)\n";
        exit_code = kExitBadInput;
        return;
      }
      exit_code = render_still(
          *spec, args->at, args->cameras.front(),
          args->width > 0 ? args->width : spec->render.width,
          args->height > 0 ? args->height : spec->render.height,
          args->out.empty() ? "out/" + spec->name + "-render/still.png" : args->out, args->force);
      return;
    }
    RecordRequest req;
    req.out = args->out.empty() ? "out/" + spec->name + "-render" : args->out;
    req.force = args->force;
    req.space_check = !args->no_space_check;
    req.render = true;
    req.format = args->format == "mp4" ? render::FrameFormat::Video : render::FrameFormat::Png;
    req.cameras = args->cameras;
    req.width = args->width;
    req.height = args->height;
    req.fps = args->fps;
    req.trails = !args->no_trails;
    req.paths = !args->no_paths;
    exit_code = run_and_record(*spec, req);
  });
}

}  // namespace cmasim::cli
