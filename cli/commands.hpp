#pragma once
// Each subcommand lives in its own file and registers itself on the CLI11 app. A registered
// command stores its exit code in `exit_code` when it runs.
namespace CLI {
class App;
}

namespace cmasim::cli {

void register_run_command(CLI::App& app, int& exit_code);
void register_validate_command(CLI::App& app, int& exit_code);
void register_render_command(CLI::App& app, int& exit_code);
void register_verify_command(CLI::App& app, int& exit_code);
void register_stress_command(CLI::App& app, int& exit_code);
void register_sweep_command(CLI::App& app, int& exit_code);
void register_view_command(CLI::App& app, int& exit_code);

// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // runtime failure (divergence, I/O error, ...)
inline constexpr int kExitBadInput = 2;  // bad world file or arguments
inline constexpr int kExitInterrupted = 130;

}  // namespace cmasim::cli
