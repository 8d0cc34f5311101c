// `sensors:` and the planner's obstacle input: every key read, defaults, inheritance, and all
// problems reported at once (the bad corpus has one file per error).
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace cmasim {
namespace {

using test::dump;
using test::load_text;

TEST(SensorKeys, EveryKeyIsRead) {
  Diagnostics diag;
  const auto w = load_text(R"(
seed: 3
duration: 1
arena: {size: [4, 4, 4]}
sensors:
  - {name: a, type: kinect_v1, position: [2, 2, 3], look_at: [2, 2, 0], rate: 15, noise: ideal,
     shadows: false, edge_fattening_px: 2, lateral_jitter_px: 0.5, seed: 99,
     obstacle_slice: [1.0, 2.5], vehicle_slice: [2.6, 2.9], min_blob_px: 20}
  - {name: b, position: [1, 1, 3], look_at: [2, 2, 0]}
planner: {type: cma, obstacles: perceived, sensor: [a, b], perceived_shape: sphere,
          perceived_margin: 0.1}
communities:
  - {name: c1, model: crazyflie2, count: 1, start: [1, 1, 1], goal: [3, 3, 1]}
  - {name: c2, model: crazyflie2, count: 1, start: [1, 3, 1], goal: [3, 1, 1],
     planner: {obstacles: truth}}
  - {name: c3, model: crazyflie2, count: 1, start: [3, 3, 2], goal: [1, 1, 2],
     planner: {sensor: b}}
)",
                           diag);
  ASSERT_TRUE(w) << dump(diag);
  ASSERT_EQ(w->sensors.size(), 2u);
  const SensorSpec& a = w->sensors[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.position_W, Vec3(2, 2, 3));
  EXPECT_EQ(a.rate_hz, 15);
  EXPECT_EQ(a.noise, SensorNoise::Ideal);
  EXPECT_FALSE(a.shadows);
  EXPECT_EQ(a.edge_fattening_px, 2);
  EXPECT_EQ(a.lateral_jitter_px, 0.5);
  EXPECT_EQ(a.seed, 99u);
  EXPECT_TRUE(a.obstacle_slice.enabled);
  EXPECT_EQ(a.obstacle_slice.near_m, 1.0);
  EXPECT_EQ(a.obstacle_slice.far_m, 2.5);
  EXPECT_TRUE(a.vehicle_slice.enabled);
  EXPECT_EQ(a.min_blob_px, 20);
  const SensorSpec& b = w->sensors[1];  // defaults
  EXPECT_EQ(b.rate_hz, 30);
  EXPECT_EQ(b.noise, SensorNoise::Realistic);
  EXPECT_TRUE(b.shadows);
  EXPECT_EQ(b.edge_fattening_px, 0);
  EXPECT_EQ(b.obstacle_slice.near_m, 0.8);
  EXPECT_EQ(b.obstacle_slice.far_m, 4.0);
  EXPECT_FALSE(b.vehicle_slice.enabled);
  EXPECT_NE(b.seed, a.seed);
  const ObstacleInput& in1 = w->communities[0].obstacle_input;
  EXPECT_EQ(in1.kind, ObstacleInputKind::Perceived);
  EXPECT_EQ(in1.sensors, (std::vector<int>{0, 1}));
  EXPECT_EQ(in1.shape, PerceivedShape::Sphere);
  EXPECT_EQ(in1.margin, 0.1);
  EXPECT_EQ(w->communities[1].obstacle_input.kind, ObstacleInputKind::Truth);
  const ObstacleInput& in3 = w->communities[2].obstacle_input;  // inherits, other sensor
  EXPECT_EQ(in3.kind, ObstacleInputKind::Perceived);
  EXPECT_EQ(in3.sensors, (std::vector<int>{1}));
  EXPECT_EQ(in3.shape, PerceivedShape::Sphere);
  // The planner itself never sees these keys: its config is a plain cma config.
  EXPECT_EQ(w->communities[0].planner.type, planner::PlannerType::Cma);
}

TEST(SensorKeys, EveryProblemAtOnceWithItsPosition) {
  Diagnostics diag;
  const auto w = load_text(R"(duration: 1
arena: {size: [4, 4, 4]}
sensors:
  - {name: a, position: [2, 2, 9], look_at: [2, 2, 0], noise: loud, rate: -1}
planner: {type: cma, obstacles: perceived, sensor: nope}
)",
                           diag);
  EXPECT_FALSE(w);
  EXPECT_GE(diag.error_count(), 4) << dump(diag);
  EXPECT_TRUE(test::has_error(diag, 4, 25, "inside the arena")) << dump(diag);
  EXPECT_TRUE(test::has_error(diag, 5, 52, "unknown sensor 'nope'")) << dump(diag);
}

}  // namespace
}  // namespace cmasim
