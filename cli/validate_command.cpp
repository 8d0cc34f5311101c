// cmasim validate FILE...: checks world files without running them.
#include <CLI/CLI.hpp>
#include <iostream>

#include "arg_checks.hpp"
#include "commands.hpp"
#include "world_input.hpp"

namespace cmasim::cli {
namespace {

struct ValidateArgs {
  std::vector<std::string> files;
  double duration = 0.0;
  std::string seed;
};

}  // namespace

void register_validate_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("validate", "Check world files without running them");
  auto args = std::make_shared<ValidateArgs>();
  cmd->add_option("files", args->files, "World files (YAML)")->required();
  // A world may leave its duration (or seed) to the command line: validate it as it would run.
  auto* duration = cmd->add_option("--duration", args->duration,
                                   "Simulated seconds, as `run --duration` would pass them")
                       ->check(number_in(0.0, 1e9, true, "s"));
  auto* seed = add_seed_option(cmd, args->seed, "Random seed, as `run --seed` would pass it");
  cmd->callback([args, duration, seed, &exit_code] {
    const LoadOptions load = load_options(duration, args->duration, seed, args->seed);
    int bad = 0;
    for (const std::string& f : args->files) {
      if (f.empty()) {
        std::cerr << "cmasim: error: a world file name is empty (an unset shell variable?)\n";
        ++bad;
      } else if (load_world_for_cli(f, load, WorldUse::Check)) {
        std::cout << f << ": ok\n";
      } else {
        ++bad;
      }
    }
    exit_code = bad == 0 ? kExitOk : kExitBadInput;
  });
}

}  // namespace cmasim::cli
