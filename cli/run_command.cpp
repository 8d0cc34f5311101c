// cmasim run [WORLD]: runs a world (default: the embedded default world) and writes its results.
#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "interrupt.hpp"
#include "job/run_job.hpp"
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
    if (holds_run_results(out) && !args->force) {
      std::cerr << "cmasim: error: '" << out
                << "' already holds results; pass --force to overwrite them\n";
      exit_code = kExitBadInput;
      return;
    }

    RunJobOptions job;
    job.out = out;
    job.progress = true;
    job.frames = args->frames;
    job.video = args->video;
    job.cameras = args->cameras;
    job.mcap = args->mcap;
    if (args->mcap_compression == "none") job.mcap_compression = McapCompressionKind::None;
    if (args->mcap_compression == "zstd") job.mcap_compression = McapCompressionKind::Zstd;
    if (args->mcap_compression == "lz4") job.mcap_compression = McapCompressionKind::Lz4;
    job.tum = args->tum;
    job.time_stamp = args->time_stamp;
    const std::atomic<bool>& stop = install_stop_handlers();
    job.stop = &stop;
    RunResult r;
    try {
      RunJobResult jr = run_job(*spec, job);
      r = std::move(jr.run);
      if (!jr.render_error.empty()) {
        std::cerr << "cmasim: error: rendering failed: " << jr.render_error << '\n';
        exit_code = kExitFailure;
        return;
      }
    } catch (const RunSetupError& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitBadInput;
      return;
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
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
