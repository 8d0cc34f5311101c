#include "cmasim/recording/flight_series.hpp"

#include <algorithm>
#include <cmath>

#include "output/proximity.hpp"

namespace cmasim {
namespace {
constexpr std::size_t kMaxPointsTotal = 4'000'000;  // 64 MB of points at most
}

FlightSeries::FlightSeries(double interval_s, int max_points_per_drone, double clearance_range)
    : max_points_(std::max(max_points_per_drone, 16)) {
  trace_.interval_s = interval_s > 0.0 ? interval_s : 0.05;
  trace_.clearance_range = clearance_range > 0.0 ? clearance_range : 5.0;
}

FlightSeries::~FlightSeries() = default;

void FlightSeries::on_start(const WorldSpec& spec, const SimState& state) {
  const std::size_t n = spec.drones.size();
  if (n > 0)
    max_points_ = static_cast<int>(
        std::clamp<std::size_t>(kMaxPointsTotal / n, 16, static_cast<std::size_t>(max_points_)));
  proximity_ = std::make_unique<Proximity>(spec, trace_.clearance_range);
  clearance_.assign(n, 0.0);
  last_v_.assign(n, Vec3::Zero());
  trace_.drones.assign(n, {});
  for (auto& s : trace_.drones) s.reserve(static_cast<std::size_t>(max_points_) + 1);
  for (std::size_t i = 0; i < n && i < state.drones.size(); ++i)
    last_v_[i] = state.drones[i].v_WB_W;
  last_t_ = state.t;
  next_t_ = state.t;
  sample(state);
}

void FlightSeries::on_step(const WorldSpec& /*spec*/, const SimState& state) {
  if (state.t + 1e-9 >= next_t_) sample(state);
}

void FlightSeries::sample(const SimState& state) {
  const std::size_t n = std::min(trace_.drones.size(), state.drones.size());
  if (n == 0) return;
  proximity_->compute_clearance(state, clearance_);  // the plot shows no separation
  const double dt = state.t - last_t_;
  for (std::size_t d = 0; d < n; ++d) {
    const Vec3& v = state.drones[d].v_WB_W;
    const double a = dt > 0.0 ? (v - last_v_[d]).norm() / dt : 0.0;
    trace_.drones[d].push_back({static_cast<float>(state.t), static_cast<float>(v.norm()),
                                static_cast<float>(a), static_cast<float>(clearance_[d])});
    last_v_[d] = v;
  }
  last_t_ = state.t;
  next_t_ += trace_.interval_s;
  if (next_t_ <= state.t) next_t_ = state.t + trace_.interval_s;
  if (trace_.drones[0].size() >= static_cast<std::size_t>(max_points_)) {
    // Keep samples 0, 2, 4, ...: evenly spaced at twice the interval. (|a| keeps the value
    // computed over the finer interval.)
    for (auto& s : trace_.drones) {
      std::size_t k = 0;
      for (std::size_t i = 0; i < s.size(); i += 2) s[k++] = s[i];
      s.resize(k);
    }
    trace_.interval_s *= 2.0;
  }
}

}  // namespace cmasim
