#pragma once
// Small worlds for engine tests, loaded through the real loader.
#include <memory>
#include <string>

#include "cmasim/spec/world_loader.hpp"

namespace cmasim::test {

// Loads YAML text; fails the test (and returns null) on any diagnostic error.
std::unique_ptr<const WorldSpec> load_test_world(const std::string& yaml);

// One drone of `model` hovering at `p` with a straight planner toward `goal`.
std::string single_drone_world(const std::string& model, const std::string& arena,
                               const std::string& start, const std::string& goal, double duration,
                               double vmax = 1.0);

}  // namespace cmasim::test
