// cmasim: the command-line front end. Subcommands are in cli/*_command.cpp.
#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cmasim: physics-coupled multi-drone simulator with the CMA planner"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cmasim 0.1.0");
  int exit_code = cmasim::cli::kExitOk;
  cmasim::cli::register_run_command(app, exit_code);
  cmasim::cli::register_validate_command(app, exit_code);
  cmasim::cli::register_render_command(app, exit_code);
  cmasim::cli::register_verify_command(app, exit_code);
  cmasim::cli::register_stress_command(app, exit_code);
  cmasim::cli::register_sweep_command(app, exit_code);
  cmasim::cli::register_view_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : cmasim::cli::kExitBadInput;
  }
  return exit_code;
}
