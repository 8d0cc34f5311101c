#pragma once
// The top-down paths plot (like the seed paper's 2D figures), drawn with Cairo (anti-aliased,
// DejaVu Sans): a title (world, seed, planners, simulated time), every drone's path in its
// community's colour with start (circle) and goal (cross) markers, each moving obstacle's track
// (faded) from its start footprint (faded) to its final footprint, static obstacles, the arena
// with a metre grid and axes, a ring where each drone contact started (coloured by kind), and a
// legend. No GL: x_W to the right, y_W up.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cmasim/render/image.hpp"
#include "cmasim/spec/observer.hpp"

namespace cmasim::render {

// Records drone positions every `interval_s` of simulated time. Memory is bounded: when a
// drone's buffer holds `max_points_per_drone` points, every other point is dropped and the
// interval doubles, so the whole path is kept at a coarser resolution.
class PathRecorder : public SimObserver {
 public:
  explicit PathRecorder(double interval_s = 0.05, int max_points_per_drone = 4096);

  void on_start(const WorldSpec& spec, const SimState& state) override;
  void on_step(const WorldSpec& spec, const SimState& state) override;
  void on_finish(const WorldSpec& spec, const SimState& state, bool complete) override;

  int drones() const { return static_cast<int>(paths_.size()); }
  const std::vector<Vec3>& path(int d) const { return paths_[static_cast<std::size_t>(d)]; }
  // Obstacle centres, sampled with the drones; final_pose(o) is its pose at the end.
  int obstacles() const { return static_cast<int>(obstacle_paths_.size()); }
  const std::vector<Vec3>& obstacle_path(int o) const {
    return obstacle_paths_[static_cast<std::size_t>(o)];
  }
  const ObstacleState& final_obstacle(int o) const {
    return final_obstacles_[static_cast<std::size_t>(o)];
  }
  double interval_s() const { return interval_s_; }
  double end_time() const { return end_t_; }  // simulated time of the last sample [s]
  // Where drone contacts started: the drone's centre then (a drone-drone contact gives one for
  // each drone). At most kMaxContacts are kept; contact_count counts them all, by ContactKind.
  struct Contact {
    Vec3 p_W;
    ContactKind kind;
  };
  static constexpr std::size_t kMaxContacts = 1 << 16;
  const std::vector<Contact>& contacts() const { return contacts_; }
  long long contact_count(ContactKind k) const {
    return contact_count_[static_cast<std::size_t>(k)];
  }

 private:
  void sample(const SimState& state);
  double interval_s_;
  int max_points_;
  double next_t_ = 0.0;
  std::vector<std::vector<Vec3>> paths_;
  std::vector<std::vector<Vec3>> obstacle_paths_;
  std::vector<ObstacleState> final_obstacles_;
  double end_t_ = 0.0;
  std::vector<Contact> contacts_;
  long long contact_count_[kContactKinds] = {};
};

// Draws the plot; width/height in pixels (the arena is fitted inside the axes, 1:1 aspect).
RgbaImage draw_paths_plot(const WorldSpec& spec, const PathRecorder& paths, int width = 1000,
                          int height = 800);
// draw_paths_plot + write_png. Throws RenderError.
void write_paths_plot(const std::string& path, const WorldSpec& spec, const PathRecorder& paths,
                      int width = 1000, int height = 800);

}  // namespace cmasim::render
