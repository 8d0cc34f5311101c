// cmasim view DIR: writes DIR/replay.html, a self-contained replay of the run in DIR.
#include <CLI/CLI.hpp>
#include <iostream>

#include "arg_checks.hpp"
#include "cmasim/web/replay.hpp"
#include "commands.hpp"

namespace cmasim::cli {

void register_view_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "view", "Write DIR/replay.html: the run in DIR as a page that opens in any browser, offline");
  auto dir = std::make_shared<std::string>();
  auto options = std::make_shared<web::ReplayOptions>();
  cmd->add_option("dir", *dir, "A run's output directory (cmasim run --out DIR)")->required();
  cmd->add_option("--rate", options->rate_hz,
                  "Frames per second of simulated time kept on the page (default 30)")
      ->check(number_in(1.0, 1000.0, false, "Hz"));
  cmd->callback([dir, options, &exit_code] {
    try {
      const web::ReplayStats s = web::write_replay_page(*dir, *options);
      std::cout << s.path << ": " << s.frames << " frames (of " << s.recorded_frames
                << " recorded), " << s.drones << " drones, " << s.obstacles << " obstacles, "
                << s.contacts << " contacts, " << (s.bytes + 512 * 1024) / (1024 * 1024)
                << " MB; open it in a browser\n";
      exit_code = kExitOk;
    } catch (const web::ReplayInputError& e) {
      for (const std::string& p : e.problems()) std::cerr << p << '\n';
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "cmasim: error: " << e.what() << '\n';
      exit_code = kExitFailure;
    }
  });
}

}  // namespace cmasim::cli
