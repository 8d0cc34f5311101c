#pragma once
// The swarm-arena-v1 scene: a 20 x 20 x 10 m box arena, N crazyflie2 drones on a grid at
// z = 5 m, M floating spheres (r = 0.3 m, 1 kg, seeded speeds of 1-3 m/s), 240 Hz, 10 s.
// Drones feel gravity; the spheres float. Both benchmark programs load it through the world
// loader, so they simulate exactly the same bodies.
#include <memory>
#include <string>

#include "cmasim/spec/world_loader.hpp"

namespace cmasim::bench {

std::string swarm_arena_yaml(int drones, int spheres, double duration = 10.0);
std::unique_ptr<const WorldSpec> load_swarm_arena(int drones, int spheres, double duration = 10.0);

// Parses "N M [duration]" from argv; exits with a usage message on error.
void parse_size(int argc, char** argv, int& drones, int& spheres, double& duration);

}  // namespace cmasim::bench
