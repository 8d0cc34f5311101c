// Closed-loop flight of both shipped models: hover, drift, velocity step response, limits.
#include <gtest/gtest.h>

#include <cmath>

#include "cmasim/engine/simulation.hpp"
#include "test_worlds.hpp"

namespace cmasim {
namespace {

class Flight : public ::testing::TestWithParam<const char*> {};

// Tracks the largest rotor speed relative to its limit over a run.
struct RotorLimitWatch : SimObserver {
  double worst = 0.0;
  void on_step(const WorldSpec& spec, const SimState& s) override {
    for (std::size_t i = 0; i < s.drones.size(); ++i) {
      const VehicleModel& m = spec.models[spec.drones[i].model];
      for (std::size_t r = 0; r < m.rotors.size(); ++r)
        worst = std::max(worst, s.drones[i].rotor_rpm[r] / m.max_rpm);
    }
  }
};

// Hover: the rotors settle at sqrt(m g / (4 kf)) within 1% (on average over the rotors), and
// 30 s of hovering with a zero velocity setpoint (goal = start) drifts less than 2 cm. To make
// the controller work for it, the centre of mass is off by 5% of the arm (a mis-mounted
// battery): the rotors must share the load unevenly, and the start transient is real.
TEST_P(Flight, HoversAtTheClosedFormRotorSpeedWithoutDrifting) {
  auto loaded = test::load_test_world(
      test::single_drone_world(GetParam(), "[10, 10, 10]", "[5, 5, 5]", "[5, 5, 5]", 30.0));
  ASSERT_TRUE(loaded);
  WorldSpec spec = *loaded;
  VehicleModel& m = spec.models[0];
  for (RotorSpec& r : m.rotors) r.p_B += Vec3(0.05, -0.03, 0.0) * m.arm_length;
  Simulation sim(spec);
  RotorLimitWatch watch;
  sim.add_observer(&watch);
  const double hover = std::sqrt(m.mass * 9.81 / (4 * m.kf));
  const Vec3 p0 = sim.state().drones[0].p_WB;
  double max_drift = 0.0, max_tilt_deg = 0.0;
  while (sim.state().t < 30.0 - 1e-9) {
    // The straight planner holds at the goal; the run would end at once, so keep stepping.
    ASSERT_NE(sim.step(), StepStatus::Diverged);
    const DroneState& d = sim.state().drones[0];
    max_drift = std::max(max_drift, (d.p_WB - p0).norm());
    max_tilt_deg = std::max(max_tilt_deg,
                            std::acos(std::min(1.0, d.q_WB.toRotationMatrix()(2, 2))) * 180 / M_PI);
  }
  const DroneState& d = sim.state().drones[0];
  const double mean_rpm = (d.rotor_rpm[0] + d.rotor_rpm[1] + d.rotor_rpm[2] + d.rotor_rpm[3]) / 4;
  EXPECT_NEAR(mean_rpm, hover, 0.01 * hover);
  EXPECT_GT(std::abs(d.rotor_rpm[0] - d.rotor_rpm[2]), 1e-3 * hover);  // the offset is felt
  EXPECT_LT(max_drift, 0.02);
  EXPECT_LT(max_tilt_deg, 5.0);
  EXPECT_LE(watch.worst, 1.0);
}

// A 1 m/s velocity step: 10-90% rise in under 1 s, overshoot under 20%, yaw within 3 degrees,
// rotors within their limit.
TEST_P(Flight, VelocityStepResponse) {
  auto spec = test::load_test_world(
      test::single_drone_world(GetParam(), "[200, 10, 10]", "[5, 5, 5]", "[190, 5, 5]", 8.0));
  ASSERT_TRUE(spec);
  Simulation sim(*spec);
  RotorLimitWatch watch;
  sim.add_observer(&watch);
  double t10 = -1, t90 = -1, peak = 0, max_yaw_deg = 0;
  while (sim.state().t < 8.0 - 1e-9) {
    ASSERT_NE(sim.step(), StepStatus::Diverged);
    const DroneState& d = sim.state().drones[0];
    const double vx = d.v_WB_W.x();
    if (t10 < 0 && vx >= 0.1) t10 = sim.state().t;
    if (t90 < 0 && vx >= 0.9) t90 = sim.state().t;
    peak = std::max(peak, vx);
    const Eigen::Matrix3d R = d.q_WB.toRotationMatrix();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    max_yaw_deg = std::max(max_yaw_deg, std::abs(yaw) * 180.0 / M_PI);
  }
  ASSERT_GT(t10, 0.0);
  ASSERT_GT(t90, 0.0);
  EXPECT_LT(t90 - t10, 1.0);
  EXPECT_LT(peak, 1.2);
  EXPECT_NEAR(sim.state().drones[0].v_WB_W.x(), 1.0, 0.02);  // settled
  EXPECT_LT(max_yaw_deg, 3.0);
  EXPECT_LE(watch.worst, 1.0);
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, Flight, ::testing::Values("crazyflie2", "quad1kg"));

}  // namespace
}  // namespace cmasim
