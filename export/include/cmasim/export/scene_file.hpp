#pragma once
// DIR/scene.json: the parts of a world that the CSV files do not carry (arena, obstacle shapes
// and meshes, communities with their colours and planners, drone sizes), written atomically
// when a run starts. `cmasim view DIR` builds the replay page from it and the CSV files, so a
// run can be replayed even after its world file changed or moved.
#include <string>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::exports {

inline constexpr int kSceneFormatVersion = 1;

// Writes scene.json into `out` atomically. Throws std::runtime_error.
void write_scene_file(const OutputDir& out, const WorldSpec& spec);

}  // namespace cmasim::exports
