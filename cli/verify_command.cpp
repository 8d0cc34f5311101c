// Placeholder until the verify subcommand lands; it only registers the name.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"

namespace cmasim::cli {

void register_verify_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("verify", "(not available in this build yet)");
  cmd->callback([&exit_code] {
    std::cerr << "cmasim verify: not available in this build yet\n";
    exit_code = kExitFailure;
  });
}

}  // namespace cmasim::cli
