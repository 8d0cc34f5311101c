#pragma once
// Clean interruption for long commands, and the guard against overwriting earlier results.
#include <atomic>
#include <filesystem>
#include <initializer_list>

namespace cmasim::cli {

// Installs SIGINT/SIGTERM/SIGHUP handlers: the first signal sets the returned flag (the command
// stops cleanly and keeps what it recorded); a second one ends the process at once.
const std::atomic<bool>& install_stop_handlers();

// True if `dir` holds any of the files an earlier run leaves (then --force is needed).
bool holds_results(const std::filesystem::path& dir, std::initializer_list<const char*> markers);

}  // namespace cmasim::cli
