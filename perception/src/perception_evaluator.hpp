#pragma once
// PerceptionEvaluator: compares blobs with the simulated obstacles, after the fact, for
// perception.csv and the summary. The only perception code that reads the truth; nothing it
// computes reaches the planner.
//
// A blob matches the true obstacle whose centre is nearest to the blob's back-projected point in
// x, y, if closer than that obstacle's horizontal bounding radius + 5 cm; the error is that
// horizontal distance (what an overhead sensor measures). An obstacle is "in view" of a frame if
// its top point lies in the image with its whole projected radius, within the sensor's range and
// the obstacle slice.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cmasim/perception/blob_detector.hpp"
#include "cmasim/perception/kinect.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

class PerceptionEvaluator {
 public:
  explicit PerceptionEvaluator(const WorldSpec& spec);
  // One frame of one sensor: match[i] (true obstacle or -1) and error[i] [m] for every blob.
  void evaluate(const SimState& state, const SensorSpec& sensor, const Intrinsics& k,
                const Eigen::Isometry3d& T_WC, std::span<const Blob> blobs, std::span<int> match,
                std::span<double> error);
  std::int64_t in_view() const { return in_view_; }
  std::int64_t detected() const { return detected_; }
  std::int64_t false_blobs() const { return false_blobs_; }
  std::int64_t matched() const { return matched_; }
  double error_quantile(double q) const;  // from a 0.1 mm histogram up to 1 m
  double max_error() const { return max_error_; }

 private:
  static constexpr int kBins = 10000;
  const WorldSpec& spec_;
  std::vector<double> top_;     // height of each obstacle's top above its centre [m]
  std::vector<double> radius_;  // horizontal bounding radius [m]
  std::vector<char> hit_;
  std::vector<std::int64_t> histogram_;
  std::int64_t in_view_ = 0, detected_ = 0, false_blobs_ = 0, matched_ = 0;
  double max_error_ = 0.0;
};

}  // namespace cmasim::perception
