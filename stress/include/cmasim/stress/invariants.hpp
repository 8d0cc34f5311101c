#pragma once
// InvariantChecker: watches one run tick by tick and records every broken physical or planner
// invariant. It reads the Simulation only (a SimInspector), so checking never changes what is
// simulated. The limits are the documented ones (docs/stress.md); tests tighten them to prove
// each check can fire.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/recording/run.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::stress {

enum class Invariant : std::uint8_t {
  NonFinite,         // a NaN or Inf in any body's state
  OutsideArena,      // a body's centre stayed outside the arena box (tunnelling)
  Interpenetration,  // two bodies overlap deeper than the limit for longer than allowed
  Energy,            // obstacle kinetic energy drifted (obstacle-only worlds without gravity)
  Momentum,          // obstacle momentum changed by more than the walls' impulse (same worlds)
  Setpoint,          // a planner setpoint is not finite or exceeds its community's vmax
  RotorSpeed,        // a rotor speed (actual or commanded) outside [0, max_rpm]
  Asleep,            // Bullet put a body to sleep
  Crash,             // the trial's process died (signal) or threw
  Timeout,           // the trial ran past its wall-time limit
  Nondeterminism,    // a rerun gave different trajectory or obstacle hashes
};
inline constexpr int kInvariantCount = 11;
std::string_view to_string(Invariant kind);  // "non_finite", "outside_arena", ...

struct InvariantLimits {
  // Interpenetration: deeper than max(min_depth, depth_fraction x the smaller body's smallest
  // half-extent), for longer than max_overlap_time. Outside the arena: a centre beyond a wall
  // for longer than max_overlap_time.
  double min_depth = 0.002;          // [m]
  double depth_fraction = 0.2;       // [-]
  double max_overlap_time = 0.1;     // [s]
  double energy_tolerance = 0.01;    // relative to the initial kinetic energy
  double momentum_tolerance = 1e-9;  // relative to the initial sum of |m v|
  double setpoint_slack = 1e-9;      // relative to vmax
};

// The first occurrence of a violation, for the report and for reproducing it.
struct Violation {
  Invariant kind = Invariant::NonFinite;
  std::int64_t tick = 0;
  double t = 0.0;       // [s]
  std::string body;     // e.g. "obstacle 12 (box, worlds/x.yaml:20:5)"
  double value = 0.0;   // the measured quantity (depth [m], relative drift, speed [m/s], ...)
  double limit = 0.0;   // the limit it broke, same unit
  std::string message;  // one human line
};

// Largest values seen, violations or not: how close a passing run came to each limit.
struct InvariantMargins {
  double max_depth = 0.0;              // deepest overlap seen [m]
  double max_outside = 0.0;            // farthest a centre went beyond a wall [m]
  double max_energy_drift = 0.0;       // |E - E0| / E0
  double max_momentum_residual = 0.0;  // |P - P0 - sum J_static| / sum |m v|
  double max_setpoint_ratio = 0.0;     // |v_setpoint| / vmax
};

class InvariantChecker final : public SimInspector {
 public:
  explicit InvariantChecker(const InvariantLimits& limits = {});

  void on_start(const Simulation& sim) override;
  void on_step(const Simulation& sim) override;
  // Records a violation found outside the tick loop (crash, timeout, nondeterminism).
  void add(Violation v);

  // True for worlds where obstacle energy and momentum have closed forms: no drones and no
  // obstacle under gravity.
  static bool conserves_obstacle_energy(const WorldSpec& spec);

  bool passed() const { return total_ == 0; }
  // Ticks (or events) on which each invariant was broken.
  const std::array<std::int64_t, kInvariantCount>& counts() const { return counts_; }
  // The first violation of each kind, in the order found.
  const std::vector<Violation>& first_violations() const { return first_; }
  const InvariantMargins& margins() const { return margins_; }

 private:
  void record(Invariant kind, const Simulation& sim, std::string body, double value, double limit,
              const std::string& what);
  void check_outside(const Simulation& sim, int body, double inside, std::int64_t max_ticks);
  std::string describe_body(const WorldSpec& spec, int body) const;
  double smallest_half_extent(const WorldSpec& spec, int body) const;

  InvariantLimits limits_;
  std::array<std::int64_t, kInvariantCount> counts_{};
  std::vector<Violation> first_;
  std::int64_t total_ = 0;
  InvariantMargins margins_;
  // Per-run state, sized in on_start.
  bool conservative_ = false;
  double energy0_ = 0.0;
  double momentum_scale_ = 0.0;
  Vec3 momentum_expected_ = Vec3::Zero();  // P0 plus every static impulse since
  std::vector<BodyPenetration> depth_;
  std::vector<double> half_extent_;          // per body (drones, then obstacles) [m]
  std::vector<std::int64_t> overlap_ticks_;  // consecutive ticks over the depth limit
  std::vector<std::int64_t> outside_ticks_;  // consecutive ticks with the centre outside
  std::vector<double> vmax_;                 // per drone [m/s]
};

}  // namespace cmasim::stress
