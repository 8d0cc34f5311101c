// swarm_cmasim N M [S]: the full cmasim loop (straight planner at 48 Hz, controller and motors
// at 240 Hz, recording at 60 Hz to files) on swarm-arena-v1. Prints steps per second and the
// real-time factor of the tick loop (set-up excluded, as for raw Bullet).
#include <cstdio>
#include <filesystem>

#include "cmasim/recording/run.hpp"
#include "swarm_scene.hpp"

int main(int argc, char** argv) {
  int n = 0, m = 0;
  double duration = 10.0;
  cmasim::bench::parse_size(argc, argv, n, m, duration);
  const auto spec = cmasim::bench::load_swarm_arena(n, m, duration);
  cmasim::RunOptions options;
  options.out_dir = (std::filesystem::temp_directory_path() /
                     ("cmasim-bench-" + std::to_string(n) + "x" + std::to_string(m)))
                        .string();
  const cmasim::RunResult r = cmasim::run_world(*spec, options);
  const double wall = r.loop_wall_time;
  std::printf("cmasim     %dx%d: %lld steps in %.3f s: %.0f steps/s, %.2fx real time\n", n, m,
              r.steps, wall, r.steps / wall, r.sim_time / wall);
  return 0;
}
