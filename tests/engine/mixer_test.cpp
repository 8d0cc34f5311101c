// The rotor mixer against hand-derived allocations.
#include <gtest/gtest.h>

#include "cmasim/engine/quad_controller.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

const VehicleModel& crazyflie() {
  static auto spec = test::load_test_world(
      test::single_drone_world("crazyflie2", "[4, 4, 4]", "[2, 2, 2]", "[2, 2, 2]", 1.0));
  return spec->models.at(0);
}

TEST(RotorMixer, UnsaturatedAllocationRealisesTheWrench) {
  const RotorMixer mixer(crazyflie());
  const double thrust = 0.3;  // N
  const Vec3 tau(1e-4, -2e-4, 5e-6);
  std::array<double, kMaxRotors> f{};
  mixer.allocate(thrust, tau, f);
  const Eigen::Vector4d w = mixer.wrench(f);
  EXPECT_NEAR(w[0], thrust, 1e-12);
  EXPECT_NEAR(w[1], tau.x(), 1e-12);
  EXPECT_NEAR(w[2], tau.y(), 1e-12);
  EXPECT_NEAR(w[3], tau.z(), 1e-12);
}

TEST(RotorMixer, PureThrustIsSharedEqually) {
  const RotorMixer mixer(crazyflie());
  std::array<double, kMaxRotors> f{};
  mixer.allocate(0.4, Vec3::Zero(), f);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i], 0.1, 1e-12);
}

// Saturation: a yaw demand larger than the rotors can give is cut, thrust and roll stay exact.
TEST(RotorMixer, YawGivesWayToThrustAndRoll) {
  const RotorMixer mixer(crazyflie());
  const double thrust = 0.5 * 4 * mixer.max_rotor_thrust();
  const Vec3 tau(2e-4, 0.0, 1.0);  // absurd yaw torque
  std::array<double, kMaxRotors> f{};
  mixer.allocate(thrust, tau, f);
  const Eigen::Vector4d w = mixer.wrench(f);
  EXPECT_NEAR(w[0], thrust, 1e-9);
  EXPECT_NEAR(w[1], tau.x(), 1e-9);
  EXPECT_GT(w[3], 0.0);  // yaw in the asked direction, but less
  EXPECT_LT(w[3], tau.z());
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(f[i], 0.0);
    EXPECT_LE(f[i], mixer.max_rotor_thrust() * (1 + 1e-12));
  }
}

// More thrust than the rotors have: all at the limit, never beyond.
TEST(RotorMixer, ThrustBeyondTheLimitSaturatesEveryRotor) {
  const RotorMixer mixer(crazyflie());
  std::array<double, kMaxRotors> f{};
  mixer.allocate(10.0, Vec3::Zero(), f);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(f[i], mixer.max_rotor_thrust());
}

}  // namespace
}  // namespace cmasim
