// Placeholder until the render subcommand lands; it only registers the name.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

namespace cmasim::cli {

void register_render_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("render", "(not available in this build yet)");
  cmd->callback([&exit_code] {
    std::cerr << "cmasim render: not available in this build yet\n";
    exit_code = kExitFailure;
  });
}

}  // namespace cmasim::cli
