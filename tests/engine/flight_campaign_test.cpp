// Robustness on fields nobody tuned for (issue 11, point 6): dynamic_field on seeds 21-120 and a
// second field (tests/data/flight/field8.yaml: 8 drones, a 30 x 20 x 8 m arena, 30 spheres of
// 0.4-0.8 m) on seeds 1-100, in full physics. Each campaign must be >= 99 % clean (every drone
// at its goal, no drone-obstacle, drone-drone or drone-arena contact). The long form: ctest label
// `campaign`, run by .ci/run, not by `make test`. Failing seeds are printed and listed in
// docs/planner.md.
#include <gtest/gtest.h>

#include <cstdio>

#include "flight_runs.hpp"

namespace cmasim::test {
namespace {

void campaign(const char* world, std::uint64_t first, std::uint64_t last) {
  int clean = 0, n = 0;
  for (std::uint64_t seed = first; seed <= last; ++seed, ++n) {
    const FlightRun r = run_flight(world, seed_options(seed));
    if (r.clean())
      ++clean;
    else
      std::printf("%s seed %llu not clean: %s\n", world, static_cast<unsigned long long>(seed),
                  r.describe().c_str());
  }
  std::printf("%s seeds %llu-%llu: %d/%d clean\n", world, static_cast<unsigned long long>(first),
              static_cast<unsigned long long>(last), clean, n);
  EXPECT_GE(clean, 0.99 * n) << clean << "/" << n << " clean";
}

TEST(FlightCampaign, DynamicFieldSeeds21To120) {
  campaign("worlds/dynamic_field.yaml", 21, 120);
}

TEST(FlightCampaign, SecondFieldSeeds1To100) {
  campaign("tests/data/flight/field8.yaml", 1, 100);
}

}  // namespace
}  // namespace cmasim::test
