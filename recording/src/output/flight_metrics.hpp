#pragma once
// Flight-quality figures, computed online and without allocation (every buffer is a member of
// fixed size). docs/output.md defines each figure with its formula and units.
//
//  - QuantileHistogram: median and p95 of a non-negative quantity from a fixed, log-binned
//    histogram (bins of ratio kRatio between 1e-4 and 1e4). Quantiles are nearest-rank; the
//    reported value is the geometric centre of the bin that holds the rank, clamped to the exact
//    minimum and maximum seen, so its relative error is at most sqrt(kRatio) - 1 (1.98 %) inside
//    [1e-4, 1e4]; below 1e-4 the value reported is 0..1e-4 (clamped to the exact range), above
//    1e4 the exact maximum. Histograms merge exactly (a community's quantiles are those of all its
//    members' samples pooled).
//  - DroneFlight: |a| and |jerk| of one drone from finite differences of its sampled velocity, and
//    the turns of its planner setpoint between consecutive planner updates.
//  - FlockOrder: the order parameters of Vasarhelyi et al. 2018 (Science Robotics 3, eaat3536),
//    averaged over samples: velocity correlation phi_corr, normalised speed phi_vel, collision
//    ratio phi_coll.
#include <array>
#include <cstdint>
#include <span>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::flight {

class QuantileHistogram {
 public:
  static constexpr double kLo = 1e-4;     // lower edge of the first bin
  static constexpr double kHi = 1e4;      // upper edge of the last bin
  static constexpr double kRatio = 1.04;  // upper / lower edge of every bin
  static constexpr int kBins = 470;       // ceil(ln(kHi / kLo) / ln(kRatio))

  void add(double x);  // non-finite or negative samples are ignored
  void merge(const QuantileHistogram& other);
  // Nearest-rank quantile (the sample of rank ceil(q n)), within the error above; NaN if empty.
  double quantile(double q) const;
  std::int64_t count() const { return count_; }
  double min() const { return min_; }
  double max() const { return max_; }
  // The largest relative error of quantile() for values inside [kLo, kHi].
  static double max_relative_error();

 private:
  // counts_[0]: below kLo; counts_[1..kBins]: the bins; counts_[kBins + 1]: above kHi.
  std::array<std::uint32_t, kBins + 2> counts_{};
  std::int64_t count_ = 0;
  double min_ = 0.0, max_ = 0.0;
};

struct Quantiles {
  double median;  // NaN without samples
  double p95;
};
Quantiles quantiles(const QuantileHistogram& h);

// A setpoint update counts toward the turn fraction only when both setpoints are at least this
// fraction of vmax: the direction of a near-zero setpoint (hovering, parked) means nothing.
inline constexpr double kTurnMinSpeedFraction = 0.1;
inline constexpr double kSharpTurnDeg = 45.0;

class DroneFlight {
 public:
  // A velocity sample at time t [s] (samples in increasing time). The acceleration of samples
  // k-1, k is (v_k - v_{k-1}) / (t_k - t_{k-1}), placed at the middle of the interval; the jerk
  // is the difference of consecutive accelerations over the distance of their times.
  void add_velocity(double t, const Vec3& v_W);
  // One planner update from setpoint v_old to v_new [m/s], for a planner of speed limit vmax.
  void add_setpoint_update(const Vec3& v_old, const Vec3& v_new, double vmax);

  const QuantileHistogram& accel() const { return accel_; }    // |a| [m/s^2]
  const QuantileHistogram& jerk() const { return jerk_; }      // |jerk| [m/s^3]
  std::int64_t turn_updates() const { return turn_updates_; }  // updates that counted
  std::int64_t sharp_turns() const { return sharp_turns_; }    // of those, turning > 45 deg
  double sharp_turn_fraction() const;                          // NaN without updates

 private:
  QuantileHistogram accel_, jerk_;
  bool have_v_ = false, have_a_ = false;
  double t_v_ = 0.0, t_a_ = 0.0;
  Vec3 v_ = Vec3::Zero(), a_ = Vec3::Zero();
  std::int64_t turn_updates_ = 0, sharp_turns_ = 0;
};

// Speed efficiency: straight start-goal distance / (vmax * time to goal); NaN if not reached.
double speed_efficiency(double straight_distance, double vmax, double time_to_goal);

// Members slower than this are left out of phi_corr (their direction is undefined).
inline constexpr double kCorrMinSpeed = 0.05;  // [m/s]

class FlockOrder {
 public:
  // One sample of the members in flight: their velocities, the flocking speed (vmax) and the
  // number of unordered pairs among them closer than their collision distance.
  void add(std::span<const Vec3> v_W, double v_flock, int colliding_pairs);

  double phi_corr() const;  // NaN without a sample of >= 2 moving members
  double phi_vel() const;   // NaN without a sample
  double phi_coll() const;  // NaN without a sample of >= 2 members
  std::int64_t samples() const { return vel_samples_; }

 private:
  double corr_sum_ = 0.0, vel_sum_ = 0.0, coll_sum_ = 0.0;
  std::int64_t corr_samples_ = 0, vel_samples_ = 0, coll_samples_ = 0;
};

}  // namespace cmasim::flight
