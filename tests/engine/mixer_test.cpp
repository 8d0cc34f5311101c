// The rotor mixer against hand-derived allocations.
#include <gtest/gtest.h>

#include <algorithm>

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

namespace cmasim {
namespace {

QuadMeasurement tilted(double tilt_deg) {
  QuadMeasurement m;
  m.q_WB = Quat(Eigen::AngleAxisd(tilt_deg * 3.14159265358979323846 / 180.0, Vec3::UnitX()));
  m.R_WB = m.q_WB.toRotationMatrix();
  return m;
}

// The tumble supervisor: tilted beyond 60 degrees for 0.5 s without a break, the motors stop
// for good; shorter or smaller tilts never disarm.
TEST(TumbleSupervisor, DisarmsAfterHalfASecondBeyondSixtyDegrees) {
  QuadController c(crazyflie(), Vec3(0, 0, -9.81));
  std::array<double, kMaxRotors> rpm{};
  const double dt = 1.0 / 240.0;
  // 0.4 s at 70 degrees, a break, 0.4 s more: never 0.5 s in a row.
  for (int i = 0; i < 96; ++i) c.update(tilted(70.0), Vec3::Zero(), dt, rpm);
  c.update(tilted(10.0), Vec3::Zero(), dt, rpm);
  for (int i = 0; i < 96; ++i) c.update(tilted(70.0), Vec3::Zero(), dt, rpm);
  EXPECT_FALSE(c.disarmed());
  // 55 degrees for a long time: a hard manoeuvre, not a crash.
  for (int i = 0; i < 480; ++i) c.update(tilted(55.0), Vec3::Zero(), dt, rpm);
  EXPECT_FALSE(c.disarmed());
  EXPECT_GT(*std::max_element(rpm.begin(), rpm.begin() + 4), 0.0);
  // 0.5 s beyond 60 degrees (120 ticks of 1/240 s) disarms, and it stays disarmed upright.
  for (int i = 0; i < 121; ++i) c.update(tilted(120.0), Vec3::Zero(), dt, rpm);
  EXPECT_TRUE(c.disarmed());
  c.update(tilted(0.0), Vec3(0, 0, 1), dt, rpm);
  for (int r = 0; r < 4; ++r) EXPECT_EQ(rpm[r], 0.0);
  c.reset();
  EXPECT_FALSE(c.disarmed());
}

}  // namespace
}  // namespace cmasim
