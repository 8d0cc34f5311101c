#include "cmasim/recording/flight_series.hpp"

#include <algorithm>
#include <cmath>

#include "output/proximity.hpp"

namespace cmasim {
namespace {
constexpr std::size_t kMaxPointsTotal = 4'000'000;  // 64 MB of points at most
constexpr std::size_t kMaxContactsTotal = 250'000;  // 2 MB of contact marks at most
constexpr std::size_t kMaxContactsPerDrone = 4096;  // more is a solid red band anyway
}  // namespace

FlightSeries::FlightSeries(double interval_s, int max_points_per_drone, double search_range)
    : max_points_(std::max(max_points_per_drone, 16)),
      search_range_(search_range > 0.0 ? search_range : 5.0) {
  trace_.interval_s = interval_s > 0.0 ? interval_s : 0.05;
}

FlightSeries::~FlightSeries() = default;

void FlightSeries::on_start(const WorldSpec& spec, const SimState& state) {
  const std::size_t n = spec.drones.size();
  if (n > 0)
    max_points_ = static_cast<int>(
        std::clamp<std::size_t>(kMaxPointsTotal / n, 16, static_cast<std::size_t>(max_points_)));
  max_contacts_ =
      n > 0 ? std::clamp<std::size_t>(kMaxContactsTotal / n, 16, kMaxContactsPerDrone) : 0;
  proximity_ = std::make_unique<Proximity>(spec, search_range_);
  clearance_.assign(n, 0.0);
  last_v_.assign(n, Vec3::Zero());
  trace_.drones.assign(n, {});
  for (auto& s : trace_.drones) s.reserve(static_cast<std::size_t>(max_points_) + 1);
  // Reserved now: contacts arrive in the tick, which allocates nothing.
  trace_.contacts.assign(n, {});
  for (auto& c : trace_.contacts) c.reserve(max_contacts_);
  std::fill(std::begin(trace_.contact_count), std::end(trace_.contact_count), 0);
  for (std::size_t i = 0; i < n && i < state.drones.size(); ++i)
    last_v_[i] = state.drones[i].v_WB_W;
  last_t_ = state.t;
  next_t_ = state.t;
  sample(state);
}

void FlightSeries::on_step(const WorldSpec& /*spec*/, const SimState& state) {
  for (const ContactEvent& e : state.new_contacts) add_contact(state.t, e);
  if (state.t + 1e-9 >= next_t_) sample(state);
}

void FlightSeries::add_contact(double t, const ContactEvent& e) {
  const auto mark = [&](int d) {
    if (d < 0 || static_cast<std::size_t>(d) >= trace_.contacts.size()) return;
    std::vector<FlightContact>& c = trace_.contacts[static_cast<std::size_t>(d)];
    if (c.size() < max_contacts_) c.push_back({static_cast<float>(t), e.kind});
  };
  switch (e.kind) {
    case ContactKind::DroneObstacle:
    case ContactKind::DroneArena:
      mark(e.a);
      break;
    case ContactKind::DroneDrone:
      mark(e.a);
      mark(e.b);
      break;
    default:
      return;  // obstacles among themselves: not the drones' flight
  }
  ++trace_.contact_count[static_cast<std::size_t>(e.kind)];
}

void FlightSeries::sample(const SimState& state) {
  const std::size_t n = std::min(trace_.drones.size(), state.drones.size());
  if (n == 0) return;
  proximity_->compute_clearance(state, clearance_);  // the plot shows no separation
  const double dt = state.t - last_t_;
  for (std::size_t d = 0; d < n; ++d) {
    // No cut-off: a drone with nothing within the grid's range searches as far as it takes.
    if (!std::isfinite(clearance_[d]))
      clearance_[d] = proximity_->nearest_clearance(state, static_cast<int>(d), Proximity::kNone);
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
