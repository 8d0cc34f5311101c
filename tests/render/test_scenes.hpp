#pragma once
// Tiny worlds built in code for the renderer tests (no loader involved).
#include <string>

#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::render::test {

// Reads the v/f lines of an OBJ file (triangles only) into MeshData, scaled.
MeshData read_obj(const std::string& path, double scale);

// A 4 x 3 x 2.5 m room with a sphere, a box and a cylinder, and two communities of two drones
// each (one with the quadrotor mesh, one with the default disc).
WorldSpec small_world();
// The state at t = 0 of a spec: drones at their starts, obstacles at their spec poses.
SimState initial_state(const WorldSpec& spec);
// An empty world (no arena drawn by the caller's options) with one sphere.
WorldSpec sphere_world(const Vec3& p_W, double radius);

}  // namespace cmasim::render::test
