#pragma once
// `planner:` blocks, read generically over planner::planner_params().
#include "loader/yaml.hpp"

#include "cmasim/planner/config.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

// Reads a planner block. The result starts from `base` when the block names no type or the
// same type as `base`, otherwise from default_planner_config(type); then every key given is
// applied and the whole is validated. Problems are reported; the returned config is still
// usable (keys in error keep their previous value).
planner::PlannerConfig read_planner(Reader& r, const YAML::Node& block,
                                    const planner::PlannerConfig& base);

}  // namespace cmasim::loader
