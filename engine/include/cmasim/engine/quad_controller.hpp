#pragma once
// The simple attitude controller: a cascade that turns a velocity setpoint into rotor speeds.
//
//   velocity error --PI--> desired acceleration (+ gravity, tilt- and accel-limited)
//     --> collective thrust along the current body z, and a desired attitude (yaw held)
//     --> attitude error (quaternion) --P--> desired body rates (limited)
//     --> rate error --P--> angular acceleration --> torques (I a + w x I w)
//     --> mixer --> per-rotor thrusts (roll/pitch and thrust keep priority over yaw)
//     --> rotor speed commands sqrt(f / kf), clamped to [0, max_rpm].
// It is pure math on plain data (no physics engine), so it can be tested in isolation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

// What the controller measures: the drone's state.
struct QuadMeasurement {
  Vec3 p_WB = Vec3::Zero();
  Quat q_WB = Quat::Identity();
  Vec3 v_WB_W = Vec3::Zero();
  Vec3 w_WB_B = Vec3::Zero();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  // q_WB as a matrix (the caller has it)
};

// Maps per-rotor thrusts [N] to the body wrench (collective thrust [N], torques [N m]) and back.
class RotorMixer {
 public:
  explicit RotorMixer(const VehicleModel& model);
  // Per-rotor thrusts realising (thrust, tau_B) as closely as the limits [0, f_max] allow.
  // Thrust and roll/pitch torques have priority; yaw gets what is left.
  void allocate(double thrust, const Vec3& tau_B, std::array<double, kMaxRotors>& f) const;
  // The wrench the given per-rotor thrusts produce.
  Eigen::Vector4d wrench(const std::array<double, kMaxRotors>& f) const;
  int rotor_count() const { return n_; }
  double max_rotor_thrust() const { return f_max_; }

 private:
  template <int N>  // N > 0: exactly N rotors; 0: n rotors
  void allocate_n(int n, double thrust, const Vec3& tau_B, std::array<double, kMaxRotors>& f) const;
  int n_;
  double f_max_;
  // Fixed sizes (unused rotor columns are zero) keep the per-step products allocation-free
  // and fast.
  Eigen::Matrix<double, 4, kMaxRotors> A_;      // [T tx ty tz]^T = A f
  Eigen::Matrix<double, kMaxRotors, 4> Apinv_;  // minimum-norm right inverse of A
};

// Tumble supervisor, as flight firmware has (the Crazyflie's locks its motors when tumbled):
// a drone tilted more than kTumbleTiltDeg for kTumbleTime_s without a break has crashed; its
// motors stop for good. Otherwise a drone knocked onto its side keeps pushing itself into the
// floor or a wall with its rotors.
inline constexpr double kTumbleTiltDeg = 60.0;
inline constexpr double kTumbleTime_s = 0.5;

class QuadController {
 public:
  QuadController(const VehicleModel& model, const Vec3& gravity_W);

  // Rotor speed commands [rpm] for one control period dt [s]; all zero once disarmed.
  void update(const QuadMeasurement& m, const Vec3& v_setpoint_W, double dt,
              std::array<double, kMaxRotors>& rotor_cmd_rpm);
  // True once the tumble supervisor has stopped the motors.
  bool disarmed() const { return disarmed_; }

  void reset();
  double yaw_setpoint() const { return yaw_sp_; }
  void set_yaw_setpoint(double yaw_rad);

 private:
  const VehicleModel& model_;
  const ControllerGains& gains_;
  Vec3 gravity_W_;
  RotorMixer mixer_;
  double tan_max_tilt_;
  double g_;  // |gravity| [m/s^2]
  Vec3 v_error_integral_W_ = Vec3::Zero();
  double yaw_sp_ = 0.0;
  Vec3 heading_W_ = Vec3::UnitX();  // (cos yaw_sp, sin yaw_sp, 0)
  double cos_tumble_tilt_;
  double tumbled_for_s_ = 0.0;  // time continuously tilted beyond kTumbleTiltDeg
  bool disarmed_ = false;
};

}  // namespace cmasim
