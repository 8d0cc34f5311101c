#include "cmasim/render/trails.hpp"

#include <algorithm>

namespace cmasim::render {

Trails::Trails(int drones, int capacity, double interval_s)
    : drones_(std::max(drones, 0)),
      capacity_(std::max(capacity, 2)),
      interval_s_(interval_s),
      points_(static_cast<std::size_t>(drones_) * static_cast<std::size_t>(capacity_)) {}

void Trails::observe(const SimState& state) {
  if (next_t_ >= 0.0 && state.t + 1e-9 < next_t_) return;
  const int n = std::min(drones_, static_cast<int>(state.drones.size()));
  for (int d = 0; d < n; ++d) {
    points_[static_cast<std::size_t>(d) * capacity_ + head_] =
        state.drones[static_cast<std::size_t>(d)].p_WB;
  }
  head_ = (head_ + 1) % capacity_;
  count_ = std::min(count_ + 1, capacity_);
  next_t_ = (next_t_ < 0.0 ? state.t : next_t_) + interval_s_;
  if (next_t_ <= state.t) next_t_ = state.t + interval_s_;  // after a jump in time
}

void Trails::clear() {
  head_ = 0;
  count_ = 0;
  next_t_ = -1.0;
}

}  // namespace cmasim::render
