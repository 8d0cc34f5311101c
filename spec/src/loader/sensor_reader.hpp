#pragma once
// `sensors:` (depth sensors) and a planner block's obstacle input (`obstacles: perceived`,
// `sensor: NAME`), docs/perception.md. Every key is checked with its file:line:col.
#include <span>
#include <string_view>

#include "cmasim/spec/world_spec.hpp"
#include "cmasim/spec/yaml.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

inline constexpr std::size_t kMaxSensors = 16;

// Reads the sequence into world.sensors (after `arena`, which bounds their positions).
void read_sensors(Reader& r, const YAML::Node& seq, WorldSpec& world);

// The planner-block keys that choose the obstacle input; read_planner skips them.
std::span<const std::string_view> obstacle_input_keys();
bool is_obstacle_input_key(std::string_view key);
// Reads them from a planner block into a copy of `base` (sensor names resolve in world.sensors).
ObstacleInput read_obstacle_input(Reader& r, const YAML::Node& planner_block,
                                  const ObstacleInput& base, const WorldSpec& world);

}  // namespace cmasim::loader
