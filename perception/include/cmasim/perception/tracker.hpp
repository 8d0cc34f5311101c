#pragma once
// Tracker: memory of obstacles across frames (the paper's future work: "memory of obstacles so
// that movement can be tracked"), which the dynamic potential fields need for their velocities.
//
// Global nearest neighbour with gating: every (detection, predicted track) pair closer than the
// gate is a candidate; candidates are taken in order of distance, each detection and track at
// most once. A track is an alpha-beta filter on position and velocity (the constant-velocity
// model), which predicts where to look; it is confirmed after `confirm_hits` detections and
// dropped after `coast_s` without one (meanwhile it coasts on its velocity). Unmatched
// detections start tracks. Distances are horizontal (x, y): overhead sensors measure those well
// and the height badly.
//
// The velocity a track reports (v_W, what the planner's dynamic fields see) is the filter's, but
// only while the track's last kVelocityWindow detections (1 s at 30 Hz) show motion at 99 %
// confidence: while the least-squares slope v of that window satisfies |v|^2 / (2 sigma_v^2) >
// the 99 % point of F(2, 2 (n - 2)), with sigma_v^2 = s^2 / sum (t_i - mean t)^2 from the fit's
// own residual variance s^2 (the test of a zero velocity when the noise is unknown). Otherwise
// it is zero. Depth noise moves a static obstacle's blob by millimetres from frame to frame;
// the filter's velocity then wanders by centimetres a second, and the potential fields, which
// weigh relative motion, turned that into detours of up to 35 % in Fig. 11. A second of data
// tells a ball rolling at 0.2 m/s (20 cm) from that noise, while the filter's velocity follows
// its bounces at once.
//
// Several sensors: all detections of one tick form one batch. A detection that lost its track
// to a nearer detection of the same batch (the same object seen by another sensor) joins that
// track instead of starting a new one; new detections closer than their radius to a track
// started in the same batch join it too.
//
// Bounded: at most `capacity` tracks; all buffers are sized at construction.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

struct Detection {
  Vec3 p_W = Vec3::Zero();  // reference point of the obstacle (see PerceivedShape) [m]
  double radius = 0.0;      // sqrt(area / pi) [m]
  double top_z = 0.0;       // height of the visible top surface [m]
  double weight = 1.0;      // area in pixels: larger views count more when fusing sensors
  int track = -1;           // out: the track id it updated or started (-1: none, capacity full)
};

inline constexpr int kVelocityWindow = 30;  // detections in a track's motion test (1 s at 30 Hz)
inline constexpr double kVelocityConfidence = 0.99;  // of the test that a velocity is not zero

struct Track {
  int id = 0;  // unique over the run
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();  // reported horizontal velocity: the filter's when moving, else 0 [m/s]
  Vec3 v_filter_W = Vec3::Zero();  // the alpha-beta filter's velocity, for prediction [m/s]
  double radius = 0.0;
  double top_z = 0.0;
  double last_t = 0.0;  // time of the last detection [s]
  int hits = 0;
  bool confirmed = false;
  // The last detections (time, x, y), a ring: the motion test's window.
  struct Sample {
    double t, x, y;
  };
  std::array<Sample, kVelocityWindow> window{};
  int window_size = 0, window_next = 0;
};

struct TrackerOptions {
  double gate_m = 0.15;     // a detection this close to a track's prediction may update it [m]
  double alpha = 0.5;       // position gain
  double beta = 0.2;        // velocity gain
  int confirm_hits = 2;     // detections before a track is used
  double coast_s = 0.5;     // a track unseen this long is dropped [s]
  double max_speed = 10.0;  // velocity estimates are clamped to this [m/s]
  int capacity = 256;
};

class Tracker {
 public:
  explicit Tracker(const TrackerOptions& options = {});
  // One batch of detections made at time t (sets Detection::track).
  void update(std::span<Detection> detections, double t);
  std::span<const Track> tracks() const { return {tracks_.data(), count_}; }
  const TrackerOptions& options() const { return options_; }

 private:
  struct Pair {
    double d2;
    int det, track;
  };
  TrackerOptions options_;
  std::vector<Track> tracks_;
  std::size_t count_ = 0;
  std::vector<Pair> pairs_;
  std::vector<char> det_used_, track_used_;
  int next_id_ = 0;
};

}  // namespace cmasim::perception
