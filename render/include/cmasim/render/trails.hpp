#pragma once
// The recent path of every drone, as the renderer draws it: a ring buffer of positions per
// drone, sampled every `interval_s` of simulated time. View state only; preallocated.
#include <cstddef>
#include <vector>

#include "cmasim/spec/sim_state.hpp"

namespace cmasim::render {

class Trails {
 public:
  Trails(int drones, int capacity, double interval_s);
  // Appends each drone's position if a sample is due (first call always samples).
  void observe(const SimState& state);
  void clear();
  int drones() const { return drones_; }
  int size() const { return count_; }  // points per drone (all drones share the count)
  // i-th oldest point of drone d, 0 <= i < size().
  const Vec3& point(int d, int i) const {
    const int slot = (head_ + capacity_ - count_ + i) % capacity_;
    return points_[static_cast<std::size_t>(d) * capacity_ + slot];
  }

 private:
  int drones_;
  int capacity_;
  double interval_s_;
  double next_t_ = -1.0;
  int head_ = 0;  // next slot to write
  int count_ = 0;
  std::vector<Vec3> points_;  // drones x capacity
};

}  // namespace cmasim::render
