// cmasim validate FILE...: checks world files without running them.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "world_input.hpp"

namespace cmasim::cli {

void register_validate_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("validate", "Check world files without running them");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("files", *files, "World files (YAML)")->required();
  cmd->callback([files, &exit_code] {
    int bad = 0;
    for (const std::string& f : *files) {
      if (load_world_for_cli(f, {}, WorldUse::Check)) {
        std::cout << f << ": ok\n";
      } else {
        ++bad;
      }
    }
    exit_code = bad == 0 ? kExitOk : kExitBadInput;
  });
}

}  // namespace cmasim::cli
