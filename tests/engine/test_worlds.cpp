#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace cmasim::test {

std::unique_ptr<const WorldSpec> load_test_world(const std::string& yaml) {
  Diagnostics diag;
  auto spec = load_world_text(yaml, "test.yaml", CMASIM_SOURCE_DIR, {}, diag);
  std::ostringstream os;
  diag.print(os);
  EXPECT_FALSE(diag.has_errors()) << os.str();
  return diag.has_errors() ? nullptr : std::move(spec);
}

std::string single_drone_world(const std::string& model, const std::string& arena,
                               const std::string& start, const std::string& goal, double duration,
                               double vmax) {
  std::ostringstream w;
  w << "duration: " << duration << "\n"
    << "arena: {size: " << arena << "}\n"
    << "communities:\n"
    << "  - {name: a, model: " << model << ", count: 1, start: " << start << ", goal: " << goal
    << ", tolerance: 0.05}\n"
    << "planner: {type: straight, rate: 48, vmax: " << vmax << ", braking_distance: 1.0}\n"
    << "record: {rate: 10}\n";
  return w.str();
}

}  // namespace cmasim::test
