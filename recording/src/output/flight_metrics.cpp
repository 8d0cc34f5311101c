#include "output/flight_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cmasim::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Bin b (1..kBins) covers [kLo r^(b-1), kLo r^b).
int bin_of(double x) {
  using H = QuantileHistogram;
  if (x < H::kLo) return 0;
  if (x >= H::kHi) return H::kBins + 1;
  const int b = 1 + static_cast<int>(std::log(x / H::kLo) / std::log(H::kRatio));
  return std::clamp(b, 1, H::kBins);
}

}  // namespace

void QuantileHistogram::add(double x) {
  if (!(x >= 0.0) || !std::isfinite(x)) return;
  ++counts_[static_cast<std::size_t>(bin_of(x))];
  min_ = count_ == 0 ? x : std::min(min_, x);
  max_ = count_ == 0 ? x : std::max(max_, x);
  ++count_;
}

void QuantileHistogram::merge(const QuantileHistogram& o) {
  if (o.count_ == 0) return;
  for (std::size_t b = 0; b < counts_.size(); ++b) counts_[b] += o.counts_[b];
  min_ = count_ == 0 ? o.min_ : std::min(min_, o.min_);
  max_ = count_ == 0 ? o.max_ : std::max(max_, o.max_);
  count_ += o.count_;
}

double QuantileHistogram::quantile(double q) const {
  if (count_ == 0) return kNaN;
  q = std::clamp(q, 0.0, 1.0);
  const std::int64_t rank =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(q * count_ - 1e-9)));
  std::int64_t seen = 0;
  for (int b = 0; b < kBins + 2; ++b) {
    seen += counts_[static_cast<std::size_t>(b)];
    if (seen < rank) continue;
    double v;
    if (b == 0)
      v = 0.5 * kLo;
    else if (b == kBins + 1)
      v = max_;
    else
      v = kLo * std::pow(kRatio, b - 0.5);  // geometric centre of the bin
    return std::clamp(v, min_, max_);
  }
  return max_;
}

double QuantileHistogram::max_relative_error() {
  return std::sqrt(kRatio) - 1.0;
}

Quantiles quantiles(const QuantileHistogram& h) {
  return {h.quantile(0.5), h.quantile(0.95)};
}

void DroneFlight::add_velocity(double t, const Vec3& v_W) {
  if (!v_W.allFinite() || !std::isfinite(t)) return;
  if (have_v_ && t > t_v_) {
    const Vec3 a = (v_W - v_) / (t - t_v_);
    const double t_a = 0.5 * (t + t_v_);
    accel_.add(a.norm());
    if (have_a_ && t_a > t_a_) jerk_.add((a - a_).norm() / (t_a - t_a_));
    a_ = a;
    t_a_ = t_a;
    have_a_ = true;
  }
  v_ = v_W;
  t_v_ = t;
  have_v_ = true;
}

void DroneFlight::add_setpoint_update(const Vec3& v_old, const Vec3& v_new, double vmax) {
  const double min_speed = kTurnMinSpeedFraction * vmax;
  const double n_old = v_old.norm(), n_new = v_new.norm();
  if (!(n_old >= min_speed && n_new >= min_speed) || n_old == 0.0 || n_new == 0.0) return;
  ++turn_updates_;
  const double c = std::clamp(v_old.dot(v_new) / (n_old * n_new), -1.0, 1.0);
  if (c < std::cos(kSharpTurnDeg * std::numbers::pi / 180.0)) ++sharp_turns_;
}

double DroneFlight::sharp_turn_fraction() const {
  return turn_updates_ > 0 ? static_cast<double>(sharp_turns_) / turn_updates_ : kNaN;
}

double speed_efficiency(double straight_distance, double vmax, double time_to_goal) {
  if (!(time_to_goal > 0.0) || !(vmax > 0.0)) return kNaN;
  return straight_distance / (vmax * time_to_goal);
}

void FlockOrder::add(std::span<const Vec3> v_W, double v_flock, int colliding_pairs) {
  const std::size_t n = v_W.size();
  if (n == 0) return;
  Vec3 sum_u = Vec3::Zero();
  double speed_sum = 0.0;
  int moving = 0;
  for (const Vec3& v : v_W) {
    const double s = v.norm();
    speed_sum += s;
    if (s >= kCorrMinSpeed) {
      sum_u += v / s;
      ++moving;
    }
  }
  if (v_flock > 0.0) {
    vel_sum_ += speed_sum / (static_cast<double>(n) * v_flock);
    ++vel_samples_;
  }
  // Mean over ordered pairs i != j of u_i . u_j = (|sum u|^2 - m) / (m (m - 1)).
  if (moving >= 2) {
    corr_sum_ += (sum_u.squaredNorm() - moving) / (static_cast<double>(moving) * (moving - 1));
    ++corr_samples_;
  }
  if (n >= 2) {
    coll_sum_ += colliding_pairs / (0.5 * static_cast<double>(n) * static_cast<double>(n - 1));
    ++coll_samples_;
  }
}

double FlockOrder::phi_corr() const {
  return corr_samples_ > 0 ? corr_sum_ / corr_samples_ : kNaN;
}
double FlockOrder::phi_vel() const {
  return vel_samples_ > 0 ? vel_sum_ / vel_samples_ : kNaN;
}
double FlockOrder::phi_coll() const {
  return coll_samples_ > 0 ? coll_sum_ / coll_samples_ : kNaN;
}

}  // namespace cmasim::flight
