#include "interrupt.hpp"

#include <csignal>

namespace cmasim::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGHUP, SIG_DFL);
}

}  // namespace

const std::atomic<bool>& install_stop_handlers() {
  // SIGHUP (the terminal closed, or a batch system's stop) is a request to stop, like SIGTERM.
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGHUP, on_stop_signal);
  return g_stop;
}

bool holds_results(const std::filesystem::path& dir, std::initializer_list<const char*> markers) {
  for (const char* f : markers)
    if (std::filesystem::exists(dir / f)) return true;
  return false;
}

}  // namespace cmasim::cli
