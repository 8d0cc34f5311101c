#include "swarm_scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace cmasim::bench {

std::string swarm_arena_yaml(int drones, int spheres, double duration) {
  // Drones on a square grid centred in the arena at z = 5 m; spheres anywhere else.
  const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(drones))));
  const double spacing = std::min(1.0, 18.0 / columns);
  const double x0 = 10.0 - 0.5 * spacing * (columns - 1);
  std::ostringstream w;
  w << "name: swarm-arena-v1\nseed: 1\nduration: " << duration << "\n"
    << "physics: {rate: 240, gravity: [0, 0, -9.81]}\n"
    << "arena: {size: [20, 20, 10]}\n";
  if (spheres > 0)
    w << "obstacles:\n  - {random: {count: " << spheres
      << ", shape: sphere, radius: [0.3, 0.3], speed: [1, 3], mass: 1}}\n";
  if (drones > 0)
    w << "communities:\n  - {name: swarm, model: crazyflie2, count: " << drones << ", start: ["
      << x0 << ", " << x0 << ", 5], spacing: " << spacing << ", goal: [" << x0 << ", " << x0
      << ", 7], tolerance: 0.05}\n";
  // A slow climb of 2 m: the drones fly for the whole run (it would end once all arrive).
  w << "planner: {type: straight, rate: 48, vmax: 0.15}\nrecord: {rate: 60}\n";
  return w.str();
}

std::unique_ptr<const WorldSpec> load_swarm_arena(int drones, int spheres, double duration) {
  Diagnostics diag;
  auto spec = load_world_text(swarm_arena_yaml(drones, spheres, duration), "swarm-arena-v1.yaml",
                              CMASIM_BENCH_SOURCE_ROOT, {}, diag);
  if (diag.has_errors()) {
    diag.print(std::cerr);
    std::exit(2);
  }
  return spec;
}

void parse_size(int argc, char** argv, int& drones, int& spheres, double& duration) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s DRONES SPHERES [DURATION_S]\n", argv[0]);
    std::exit(2);
  }
  drones = std::atoi(argv[1]);
  spheres = std::atoi(argv[2]);
  duration = argc > 3 ? std::atof(argv[3]) : 10.0;
}

}  // namespace cmasim::bench
