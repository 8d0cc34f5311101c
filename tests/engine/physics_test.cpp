// Bullet set-up checked against closed forms: free fall, elastic impacts, energy of a gas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "physics/bullet_world.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

TEST(BulletPrecision, LibraryMatchesHeaders) {
  EXPECT_NO_THROW(check_bullet_precision());
}

// A drone with its rotors off falls freely. Bullet integrates semi-implicitly (v first, then
// p), so after n steps of h the drop is g h^2 n (n + 1) / 2: exactly that to 1e-9, and within
// 0.1% of the continuous 1/2 g t^2 once n > 1000 (the relative gap is 1/n). (Drones never
// substep: only fast obstacles do.)
TEST(Physics, FreeFallMatchesClosedForm) {
  auto spec = test::load_test_world(
      test::single_drone_world("crazyflie2", "[10, 10, 200]", "[5, 5, 190]", "[5, 5, 190]", 10.0));
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double h = 1.0 / spec->physics.rate_hz, g = 9.81;
  const int n = 1200;  // 5 s at 240 Hz
  for (int i = 0; i < n; ++i) world.step(h);
  DroneState s;
  Eigen::Matrix3d R_WB;
  world.read_drone(0, s, R_WB);
  const double drop = 190.0 - s.p_WB.z();
  EXPECT_NEAR(drop, g * h * h * n * (n + 1) / 2.0, 1e-9 * drop);
  const double t = n * h;
  EXPECT_NEAR(drop, 0.5 * g * t * t, 1e-3 * 0.5 * g * t * t);
  EXPECT_NEAR(s.v_WB_W.z(), -g * t, 1e-9 * g * t);
  EXPECT_NEAR(s.p_WB.x(), 5.0, 1e-12);
}

std::string two_spheres(double v1, double v2, double m1, double m2) {
  std::ostringstream w;
  w << "duration: 10\narena: {size: [20, 10, 10]}\nobstacles:\n"
    << "  - {shape: sphere, radius: 0.5, position: [5, 5, 5], velocity: [" << v1
    << ", 0, 0], mass: " << m1 << "}\n"
    << "  - {shape: sphere, radius: 0.5, position: [10, 5, 5], velocity: [" << v2
    << ", 0, 0], mass: " << m2 << "}\n";
  return w.str();
}

// Head-on elastic impact of unequal masses: v1' = ((m1-m2) v1 + 2 m2 v2) / (m1+m2), etc.
// Tolerance 1e-6 relative: the sequential-impulse solver converges to the exact impulse for a
// single contact pair.
TEST(Physics, HeadOnImpactIsElastic) {
  const double m1 = 1.0, m2 = 3.0, v1 = 2.0, v2 = -1.0;
  auto spec = test::load_test_world(two_spheres(v1, v2, m1, m2));
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double h = 1.0 / spec->physics.rate_hz;
  for (int i = 0; i < 480; ++i) world.step(h);  // they meet after 4/3 s, walls after > 2 s
  ObstacleState a, b;
  world.read_obstacle(0, a);
  world.read_obstacle(1, b);
  const double v1_after = ((m1 - m2) * v1 + 2 * m2 * v2) / (m1 + m2);
  const double v2_after = ((m2 - m1) * v2 + 2 * m1 * v1) / (m1 + m2);
  EXPECT_NEAR(a.v_WO_W.x(), v1_after, 1e-6 * std::abs(v1_after));
  EXPECT_NEAR(b.v_WO_W.x(), v2_after, 1e-6 * std::abs(v2_after));
  EXPECT_NEAR(m1 * a.v_WO_W.x() + m2 * b.v_WO_W.x(), m1 * v1 + m2 * v2, 1e-9);
}

// A zero-g gas of spheres bouncing off each other and the walls for 10 s keeps its kinetic
// energy within 0.1% and its total momentum only changes through wall impacts (checked with
// the walls made of the same material: energy is the sharp test).
TEST(Physics, SphereGasKeepsItsEnergy) {
  auto spec = test::load_test_world(R"(
duration: 10
seed: 3
arena: {size: [6, 6, 6]}
obstacles:
  - {random: {count: 60, shape: sphere, radius: [0.1, 0.3], speed: [0.5, 3.0]}}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double e0 = world.obstacle_kinetic_energy();
  ASSERT_GT(e0, 0.0);
  const double h = 1.0 / spec->physics.rate_hz;
  for (int i = 0; i < 2400; ++i) world.step(h);
  EXPECT_NEAR(world.obstacle_kinetic_energy() / e0, 1.0, 1e-3);
  EXPECT_FALSE(world.any_body_asleep());
  for (int i = 0; i < world.obstacle_count(); ++i) {
    ObstacleState s;
    world.read_obstacle(i, s);
    EXPECT_TRUE((s.p_WO.array() > 0.0).all() && (s.p_WO.array() < 6.0).all()) << i;
  }
}

// In zero g with no walls touched, momentum is conserved through every collision.
TEST(Physics, MomentumConservedAcrossCollisions) {
  auto spec = test::load_test_world(R"(
duration: 10
physics: {gravity: [0, 0, 0]}
arena: {size: [40, 40, 40]}
obstacles:
  - {shape: sphere, radius: 0.5, position: [18, 20, 20], velocity: [1, 0.1, 0], mass: 2}
  - {shape: sphere, radius: 0.4, position: [22, 20.3, 20], velocity: [-1, 0, 0.05], mass: 1}
  - {shape: box, size: [1, 1, 1], position: [20, 23, 20], velocity: [0, -1.2, 0], mass: 1.5}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const Vec3 p0 = world.obstacle_momentum();
  const double h = 1.0 / spec->physics.rate_hz;
  for (int i = 0; i < 1200; ++i) world.step(h);
  EXPECT_LT((world.obstacle_momentum() - p0).norm(), 1e-9);
}

// Torque-free rotation of an asymmetric box (spinning near its unstable middle axis): the
// angular momentum in the world frame and the kinetic energy are constants of the motion.
// The engine's DLM splitting keeps L to rounding (1e-9 relative) and E without drift (1e-4
// over 20 s; Bullet's own implicit gyroscopic step loses ~30% here).
TEST(Physics, TumblingBoxKeepsMomentumAndEnergy) {
  auto spec = test::load_test_world(R"(
duration: 20
arena: {size: [20, 20, 20]}
obstacles:
  - {shape: box, size: [0.4, 0.2, 0.1], position: [10, 10, 10], mass: 1.6,
     angular_velocity: [0.1, 6.0, 0.2]}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double m = 1.6, a = 0.4, b = 0.2, c = 0.1;
  const Vec3 I_B(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12);
  const auto momentum = [&] {
    ObstacleState s;
    world.read_obstacle(0, s);
    const Vec3 w_B = s.q_WO.conjugate() * s.w_WO_W;
    return Vec3(s.q_WO * I_B.cwiseProduct(w_B));
  };
  const Vec3 L0 = momentum();
  const double e0 = world.obstacle_kinetic_energy();
  const double h = 1.0 / spec->physics.rate_hz;
  double max_drift = 0.0;
  for (int i = 0; i < 4800; ++i) {
    world.step(h);
    max_drift = std::max(max_drift, std::abs(world.obstacle_kinetic_energy() / e0 - 1.0));
  }
  EXPECT_LT((momentum() - L0).norm(), 1e-9 * L0.norm());
  EXPECT_LT(max_drift, 1e-4);
  // It really tumbles (the intermediate-axis flip), so the test is not a steady spin.
  ObstacleState s;
  world.read_obstacle(0, s);
  EXPECT_GT((s.w_WO_W - spec->obstacles[0].w_WO_W).norm(), 1.0);
}

// A 10 cm sphere at 30 m/s crosses more than its radius per 240 Hz step: the engine substeps,
// so its impact is an ordinary elastic contact (Bullet's continuous collision response would
// stop it, keeping little of its energy). Closed form: equal masses head on swap velocities.
TEST(Physics, FastSmallSpheresSubstepAndStayElastic) {
  auto spec = test::load_test_world(R"(
duration: 1
arena: {size: [10, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.1, position: [2, 2, 2], velocity: [30, 0, 0]}
  - {shape: sphere, radius: 0.1, position: [8, 2, 2], velocity: [-30, 0, 0]}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double h = 1.0 / spec->physics.rate_hz;
  for (int i = 0; i < 24; ++i) world.step(h);  // they meet after 0.097 s; walls after 0.2 s
  // 30 m/s x h = 0.125 m, a quarter of the 0.1 m half-extent is 0.025 m: 5 substeps.
  EXPECT_GE(world.last_substeps(), 5);
  EXPECT_LE(world.last_substeps(), 6);
  ObstacleState a, b;
  world.read_obstacle(0, a);
  world.read_obstacle(1, b);
  EXPECT_NEAR(a.v_WO_W.x(), -30.0, 1e-3 * 30.0);
  EXPECT_NEAR(b.v_WO_W.x(), 30.0, 1e-3 * 30.0);
}

// A drone with its rotors off lands on the floor, is knocked by a ball and slides (the floor
// is frictionless) into a wall and along it. It stays on the floor and inside the walls: its
// centre never more than 2 mm closer to a face than its collision radius. (With a contact
// breaking threshold of exactly 0, rounding made Bullet drop such contacts every few steps and
// the drone sank and left through the wall.)
TEST(Physics, KnockedDroneSlidesOnTheFloorWithoutSinking) {
  auto spec = test::load_test_world(R"(
duration: 10
arena: {size: [3, 3, 3]}
obstacles:
  - {shape: sphere, radius: 0.1, position: [0.3, 1.45, 0.12], velocity: [0.8, 0.1, 0], mass: 0.5}
communities:
  - {name: a, model: crazyflie2, count: 1, start: [1, 1.5, 0.5], goal: [1, 1.5, 0.5]}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  const double r = spec->models[0].collision_radius, size = 3.0, h = 1.0 / spec->physics.rate_hz;
  double worst = 0.0;  // deepest the centre came inside the radius of a face [m]
  bool knocked = false;
  for (int i = 0; i < 2400; ++i) {
    world.step(h);
    DroneState s;
    Eigen::Matrix3d R_WB;
    world.read_drone(0, s, R_WB);
    if (i < 240) continue;  // landed after 0.3 s
    knocked = knocked || s.v_WB_W.head<2>().norm() > 0.05;
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, r - s.p_WB[k]);
      if (k < 2) worst = std::max(worst, s.p_WB[k] - (size - r));
    }
  }
  EXPECT_TRUE(knocked);
  EXPECT_LT(worst, 0.002);
}

// Nothing ever sleeps, even a body at rest in mid-air for longer than Bullet's 2 s.
TEST(Physics, BodiesNeverSleep) {
  auto spec = test::load_test_world(R"(
duration: 5
arena: {size: [4, 4, 4]}
obstacles:
  - {shape: sphere, radius: 0.3, position: [2, 2, 2]}
)");
  ASSERT_TRUE(spec);
  BulletWorld world(*spec);
  for (int i = 0; i < 960; ++i) world.step(1.0 / 240);
  EXPECT_FALSE(world.any_body_asleep());
}

}  // namespace
}  // namespace cmasim
