#pragma once
// `planner:` blocks, read generically over planner::planner_params().
#include "cmasim/spec/yaml.hpp"

#include "cmasim/planner/config.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

// The type name of a planner whose setpoints come from outside the simulator (Python). It is
// not a planner of planner/: the loader marks the community, the engine asks its hook.
inline constexpr std::string_view kExternalPlannerType = "external";

// A planner block as read: a built-in planner's config, or an external planner (then only
// `rate` and `vmax` of `config` mean anything; the rest keeps the straight defaults).
struct PlannerChoice {
  planner::PlannerConfig config;
  bool external = false;
};

// Reads a planner block. The result starts from `base` when the block names no type or the
// same type as `base`, otherwise from default_planner_config(type); then every key given is
// applied and the whole is validated. Problems are reported; the returned config is still
// usable (keys in error keep their previous value). An external planner takes `rate` and
// `vmax` alone: any other key is an error.
PlannerChoice read_planner(Reader& r, const YAML::Node& block, const PlannerChoice& base);

}  // namespace cmasim::loader
