// Simultaneous contacts between obstacles stay elastic (ElasticImpacts, before Bullet's solver).
// Closed forms: kinetic energy is a constant of every zero-g, e = 1 world; a flat face bounces
// straight back; each pair impulse leaves the pair's normal velocity reversed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "physics/bullet_world.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

// Steps `world` for `seconds` and returns the largest relative kinetic-energy drift seen.
double max_energy_drift(BulletWorld& world, const WorldSpec& spec, double seconds) {
  const double e0 = world.obstacle_kinetic_energy();
  const double h = 1.0 / spec.physics.rate_hz;
  double drift = 0.0;
  for (int i = 0; i < static_cast<int>(seconds / h); ++i) {
    world.step(h);
    drift = std::max(drift, std::abs(world.obstacle_kinetic_energy() / e0 - 1.0));
  }
  return drift;
}

// A 10 g ball squeezed between the wall and a 10 kg ball closing on it touches both at once,
// many times over, until the heavy ball turns back. Bullet's simultaneous solve alone changes
// the energy by several per cent here; pairwise impacts keep it to rounding (1e-9).
TEST(Impacts, LightBallSqueezedAgainstAWallKeepsTheEnergy) {
  auto spec = test::load_test_world(R"(
duration: 3
arena: {size: [10, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.1, position: [0.5, 2, 2], velocity: [-1, 0, 0], mass: 0.01}
  - {shape: sphere, radius: 0.5, position: [2, 2, 2], velocity: [-3, 0, 0], mass: 10}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  EXPECT_LT(max_energy_drift(world, *spec, 3.0), 1e-9);
  // The heavy ball has turned back (its energy went to the light ball and returned).
  ObstacleState heavy;
  world.read_obstacle(1, heavy);
  EXPECT_GT(heavy.v_WO_W.x(), 0.0);
}

// A box lying flat meets the floor on four contact points at once. One impulse at their
// centroid returns it straight up with no spin: v' = -v to 1e-9, |w'| < 1e-9 rad/s.
TEST(Impacts, FlatBoxBouncesStraightBack) {
  auto spec = test::load_test_world(R"(
duration: 1
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: box, size: [1, 0.6, 0.2], position: [2, 2, 1], velocity: [0, 0, -2], mass: 3}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double h = 1.0 / spec->physics.rate_hz;
  for (int i = 0; i < 240; ++i) world.step(h);  // floor at t = 0.45 s, ceiling after 1.9 s
  ObstacleState s;
  world.read_obstacle(0, s);
  EXPECT_NEAR(s.v_WO_W.z(), 2.0, 1e-9);
  EXPECT_NEAR(s.v_WO_W.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.v_WO_W.y(), 0.0, 1e-9);
  EXPECT_LT(s.w_WO_W.norm(), 1e-9);
}

// A sphere strikes a small, tilted static triangle-mesh crate near a corner, where several
// triangles report contacts with different normals (the geometry of a stress trial in which
// Bullet alone gave this sphere 5 % more energy). Its energy is kept to 1e-9 and it bounces.
TEST(Impacts, SphereOnAStaticMeshCornerKeepsItsEnergy) {
  auto spec = test::load_test_world(R"(
duration: 1
arena: {size: [4, 6, 9]}
obstacles:
  - {shape: mesh, file: models/meshes/crate.obj, scale: 0.191853, position: [1.48434, 3.23478, 6.76227],
     orientation_deg: [-104.055, -14.0221, 162.032], mass: 0}
  - {shape: sphere, radius: 0.38518485, position: [1.046229, 3.303556, 7.030708],
     velocity: [5.979342, -0.880023, 0.280971], mass: 165.98}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  EXPECT_LT(max_energy_drift(world, *spec, 0.2), 1e-9);
  ObstacleState s;
  world.read_obstacle(1, s);
  EXPECT_LT(s.v_WO_W.x(), 0.0);  // bounced back
}

// A dense, fast zero-g gas of every shape, heavy and light bodies mixed (the mass ratio of
// about 100 that made the stress campaign's gases gain up to 13% in 20 s). 1 s keeps its
// energy within 1e-3 (the stress invariant allows 1e-2 over a whole trial).
TEST(Impacts, DenseMixedGasKeepsItsEnergy) {
  auto spec = test::load_test_world(R"(
duration: 2
seed: 11
physics: {rate: 120}
arena: {size: [2, 3, 2]}
obstacles:
  - {random: {count: 60, shape: cylinder, radius: [0.1, 0.15], height: [0.2, 0.3],
              mass: [5, 10], speed: [10, 20]}}
  - {random: {count: 30, shape: box, size: [0.1, 0.2], mass: [20, 40], speed: [5, 10]}}
  - {random: {count: 30, shape: sphere, radius: [0.05, 0.08], mass: [0.2, 0.4], speed: [0, 2]}}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  EXPECT_LT(max_energy_drift(world, *spec, 2.0), 1e-3);
}

}  // namespace
}  // namespace cmasim
