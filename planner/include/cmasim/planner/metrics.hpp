#pragma once
// Metrics shared by the planners, the kinematic harness and the run summary.
#include <span>

#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

// Order parameter of a set of velocities: the mean pairwise cosine
//   phi = 1/(n(n-1)) sum_{i != j} v_i.v_j / (|v_i||v_j|) = (|sum_i u_i|^2 - n) / (n(n-1)),
// over the n velocities that are not zero (u_i = v_i/|v_i|). 1 = all parallel; about 0 for random
// headings; 0 when fewer than two velocities are non-zero. O(n).
double order_parameter(std::span<const Vec3> v_W);

// Detects a stall: over consecutive windows of `window_s` seconds, the distance to the goal must
// shrink by at least `progress_m`. The verdict changes only at window ends.
class StallDetector {
 public:
  void configure(double window_s, double progress_m) {
    window_s_ = window_s;
    progress_m_ = progress_m;
  }
  // Starts a fresh window at time t with the current distance; clears the verdict.
  void reset(double t, double distance) {
    t0_ = t;
    d0_ = distance;
    started_ = true;
    stalled_ = false;
  }
  // Feeds one observation; returns the current verdict.
  bool update(double t, double distance) {
    if (!started_) {
      reset(t, distance);
      return false;
    }
    if (t - t0_ >= window_s_) {
      stalled_ = d0_ - distance < progress_m_;
      t0_ = t;
      d0_ = distance;
    }
    return stalled_;
  }
  bool stalled() const { return stalled_; }

 private:
  double window_s_ = 2.0, progress_m_ = 0.2;
  double t0_ = 0.0, d0_ = 0.0;
  bool started_ = false, stalled_ = false;
};

}  // namespace cmasim::planner
