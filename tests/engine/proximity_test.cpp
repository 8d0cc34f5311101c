// Proximity (the summary's min_separation / min_clearance, and the flight plot's clearance)
// against an all-pairs reference, on a crowded scene of every obstacle shape with drones placed
// so that many pairs fall near the search range's edge, and some far outside the obstacles'
// bounding box (where the nearest search's grid coordinates are clamped). Ranges: the summary's
// 0.5 m, the flight plot's 5 m, and one in between.
#include "output/proximity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cmasim/spec/rng.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

class ProximityRange : public ::testing::TestWithParam<double> {};

TEST_P(ProximityRange, MatchesAllPairsOnACrowdedScene) {
  auto spec = test::load_test_world(R"(
duration: 1
arena: {size: [8, 6, 4]}
obstacles:
  - {random: {count: 40, shape: sphere, radius: [0.1, 0.5], speed: [0, 1]}}
  - {random: {count: 30, shape: box, size: [0.2, 0.8], speed: [0, 1]}}
  - {random: {count: 30, shape: cylinder, radius: [0.1, 0.4], height: [0.2, 1.0], speed: [0, 1]}}
communities:
  - {name: a, model: crazyflie2, count: 60, start: [0.5, 0.5, 0.5], spacing: 0.3,
     goal: [4, 3, 3]}
)");
  ASSERT_NE(spec, nullptr);
  const double range = GetParam();
  Proximity proximity(*spec, range);

  // Random poses: drones packed into one corner, even inside obstacles, obstacles turned at random.
  Xoshiro256 rng(42, 0);  // the project's generator: no global randomness in tests
  SimState state;
  state.drones.resize(spec->drones.size());
  state.obstacles.resize(spec->obstacles.size());
  for (int trial = 0; trial < 5; ++trial) {
    for (std::size_t i = 0; i < state.drones.size(); ++i)
      state.drones[i].p_WB = i % 10 == 9  // outside the arena, beyond every obstacle
                                 ? Vec3(rng.uniform(-6, 14), rng.uniform(-6, 12), rng.uniform(5, 9))
                                 : Vec3(rng.uniform(0, 3), rng.uniform(0, 3), rng.uniform(0, 2));
    for (std::size_t j = 0; j < state.obstacles.size(); ++j) {
      state.obstacles[j].p_WO = spec->obstacles[j].p_WO;
      state.obstacles[j].q_WO =
          Quat(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))
              .normalized();
    }
    std::vector<double> separation, clearance, clearance_only;
    proximity.compute(state, separation, clearance);
    proximity.compute_clearance(state, clearance_only);
    EXPECT_EQ(clearance_only, clearance);

    int near_drones = 0, near_obstacles = 0;
    for (std::size_t i = 0; i < state.drones.size(); ++i) {
      const Vec3& p = state.drones[i].p_WB;
      double sep = Proximity::kNone, clear = Proximity::kNone;
      for (std::size_t j = 0; j < state.drones.size(); ++j) {
        const double d = (state.drones[j].p_WB - p).norm();
        if (j != i && d <= range) sep = std::min(sep, d);
      }
      const double r = spec->models[spec->drones[i].model].bounding_radius();
      for (std::size_t j = 0; j < state.obstacles.size(); ++j) {
        const ObstacleState& s = state.obstacles[j];
        const double d = signed_distance_W(spec->obstacles[j], s.p_WO, s.q_WO, p) - r;
        if (d <= range) clear = std::min(clear, d);
      }
      near_drones += std::isfinite(sep);
      near_obstacles += std::isfinite(clear);
      // The same arithmetic on the same pairs: exactly equal, not merely close.
      EXPECT_EQ(separation[i], sep) << "drone " << i << ", trial " << trial;
      EXPECT_EQ(clearance[i], clear) << "drone " << i << ", trial " << trial;
    }
    // The scene is crowded enough that both searches find something for many drones.
    EXPECT_GT(near_drones, 10);
    EXPECT_GT(near_obstacles, 10);
  }
}

INSTANTIATE_TEST_SUITE_P(Ranges, ProximityRange, ::testing::Values(0.5, 1.7, 5.0));

// The minima of summary.json and flight.png have no cut-off: beyond the grid's range,
// nearest_clearance / nearest_separation find the nearest obstacle and drone however far, and
// only nearer than the limit asked for. Drones spread over and far outside a sparse field.
TEST(Proximity, BeyondTheRangeFindsTheNearestHoweverFar) {
  auto spec = test::load_test_world(R"(
duration: 1
arena: {size: [40, 30, 10]}
obstacles:
  - {random: {count: 6, shape: sphere, radius: [0.1, 0.5]}}
  - {random: {count: 6, shape: box, size: [0.2, 0.8]}}
communities:
  - {name: a, model: crazyflie2, count: 12, start: [1, 1, 1], spacing: 3, goal: [30, 20, 5]}
)");
  ASSERT_NE(spec, nullptr);
  Proximity proximity(*spec, 0.5);
  Xoshiro256 rng(7, 0);
  SimState state;
  state.drones.resize(spec->drones.size());
  state.obstacles.resize(spec->obstacles.size());
  for (std::size_t j = 0; j < state.obstacles.size(); ++j) {
    state.obstacles[j].p_WO = spec->obstacles[j].p_WO;
    state.obstacles[j].q_WO = spec->obstacles[j].q_WO;
  }
  for (std::size_t i = 0; i < state.drones.size(); ++i)
    state.drones[i].p_WB = Vec3(rng.uniform(-30, 70), rng.uniform(-20, 50), rng.uniform(0, 10));
  std::vector<double> separation, clearance;
  proximity.compute(state, separation, clearance);
  int far = 0;
  for (std::size_t i = 0; i < state.drones.size(); ++i) {
    const Vec3& p = state.drones[i].p_WB;
    double sep = Proximity::kNone, clear = Proximity::kNone;
    for (std::size_t j = 0; j < state.drones.size(); ++j)
      if (j != i) sep = std::min(sep, (state.drones[j].p_WB - p).norm());
    const double r = spec->models[spec->drones[i].model].bounding_radius();
    for (std::size_t j = 0; j < state.obstacles.size(); ++j) {
      const ObstacleState& s = state.obstacles[j];
      clear = std::min(clear, signed_distance_W(spec->obstacles[j], s.p_WO, s.q_WO, p) - r);
    }
    far += clear > 0.5 && sep > 0.5;
    const int d = static_cast<int>(i);
    EXPECT_DOUBLE_EQ(proximity.nearest_clearance(state, d, Proximity::kNone), clear) << i;
    EXPECT_DOUBLE_EQ(proximity.nearest_separation(d, Proximity::kNone), sep) << i;
    // A limit below the nearest finds nothing; one above it finds the same.
    EXPECT_EQ(proximity.nearest_clearance(state, d, 0.5 * clear), Proximity::kNone) << i;
    EXPECT_DOUBLE_EQ(proximity.nearest_clearance(state, d, 2.0 * clear), clear) << i;
    EXPECT_EQ(proximity.nearest_separation(d, 0.5 * sep), Proximity::kNone) << i;
  }
  EXPECT_GT(far, 8);  // the test is about distances beyond the range
}

// Nothing to measure: no obstacle, no other drone.
TEST(Proximity, NothingToMeasureIsNone) {
  auto spec = test::load_test_world(R"(
duration: 1
arena: {size: [8, 6, 4]}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [4, 3, 3]}
)");
  ASSERT_NE(spec, nullptr);
  Proximity proximity(*spec, 0.5);
  SimState state;
  state.drones.resize(1);
  state.drones[0].p_WB = Vec3(1, 1, 1);
  std::vector<double> separation, clearance;
  proximity.compute(state, separation, clearance);
  EXPECT_EQ(proximity.nearest_clearance(state, 0, Proximity::kNone), Proximity::kNone);
  EXPECT_EQ(proximity.nearest_separation(0, Proximity::kNone), Proximity::kNone);
}

}  // namespace
}  // namespace cmasim
