// Top-down paths plot, drawn into a raster: x_W right, y_W up, metres on both axes.
#include "cmasim/render/paths_plot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "cmasim/render/renderer.hpp"
#include "raster.hpp"

namespace cmasim::render {
namespace {

constexpr std::size_t kMaxPointsTotal = 4'000'000;  // ~96 MB of Vec3 at most

Rgba to_color(const Eigen::Vector3f& c) {
  auto b = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return {b(c.x()), b(c.y()), b(c.z()), 255};
}

// Points whose convex hull is the obstacle's footprint in the xy plane, at its start pose.
std::vector<Eigen::Vector2d> footprint(const WorldSpec& spec, const ObstacleSpec& o) {
  std::vector<Vec3> local;
  switch (o.shape) {
    case ShapeKind::Sphere:
      for (int i = 0; i < 48; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 48;
        local.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), 0.0);
      }
      // A sphere's footprint is the same circle in any orientation.
      {
        std::vector<Eigen::Vector2d> out;
        for (const Vec3& p : local) out.emplace_back(o.p_WO.x() + p.x(), o.p_WO.y() + p.y());
        return out;
      }
    case ShapeKind::Cylinder:
      for (int i = 0; i < 32; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 32;
        for (double z : {-0.5 * o.height, 0.5 * o.height}) {
          local.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), z);
        }
      }
      break;
    case ShapeKind::Mesh:
      if (o.mesh >= 0 && o.mesh < static_cast<int>(spec.meshes.size())) {
        const auto& v = spec.meshes[static_cast<std::size_t>(o.mesh)].vertices;
        const std::size_t stride = std::max<std::size_t>(1, v.size() / 20000);  // bound the work
        for (std::size_t i = 0; i < v.size(); i += stride) local.push_back(v[i]);
        break;
      }
      [[fallthrough]];
    case ShapeKind::Box:
      for (int i = 0; i < 8; ++i) {
        local.emplace_back((i & 1 ? 0.5 : -0.5) * o.size.x(), (i & 2 ? 0.5 : -0.5) * o.size.y(),
                           (i & 4 ? 0.5 : -0.5) * o.size.z());
      }
      break;
  }
  const Eigen::Matrix3d R = o.q_WO.normalized().toRotationMatrix();
  std::vector<Eigen::Vector2d> out;
  out.reserve(local.size());
  for (const Vec3& p : local) {
    const Vec3 w = o.p_WO + R * p;
    out.emplace_back(w.x(), w.y());
  }
  return raster::convex_hull(std::move(out));
}

}  // namespace

PathRecorder::PathRecorder(double interval_s, int max_points_per_drone)
    : interval_s_(interval_s > 0.0 ? interval_s : 0.05),
      max_points_(std::max(max_points_per_drone, 16)) {}

void PathRecorder::on_start(const WorldSpec& spec, const SimState& state) {
  const std::size_t n = spec.drones.size();
  if (n > 0) {
    max_points_ = static_cast<int>(std::clamp<std::size_t>(
        std::min<std::size_t>(static_cast<std::size_t>(max_points_), kMaxPointsTotal / n), 16,
        static_cast<std::size_t>(max_points_)));
  }
  paths_.assign(n, {});
  // Preallocate when that is cheap; otherwise growth is amortised (an output artefact).
  const bool prealloc = n * static_cast<std::size_t>(max_points_) <= kMaxPointsTotal / 4;
  for (auto& p : paths_) p.reserve(prealloc ? static_cast<std::size_t>(max_points_) + 1 : 64);
  next_t_ = state.t;
  sample(state);
}

void PathRecorder::on_step(const WorldSpec& /*spec*/, const SimState& state) {
  if (state.t + 1e-9 >= next_t_) sample(state);
}

void PathRecorder::on_finish(const WorldSpec& /*spec*/, const SimState& state, bool /*complete*/) {
  // The final position, so every path ends where its drone stopped.
  const std::size_t n = std::min(paths_.size(), state.drones.size());
  for (std::size_t d = 0; d < n; ++d) {
    if (paths_[d].empty() || paths_[d].back() != state.drones[d].p_WB) {
      paths_[d].push_back(state.drones[d].p_WB);
    }
  }
}

void PathRecorder::sample(const SimState& state) {
  const std::size_t n = std::min(paths_.size(), state.drones.size());
  for (std::size_t d = 0; d < n; ++d) paths_[d].push_back(state.drones[d].p_WB);
  next_t_ += interval_s_;
  if (next_t_ <= state.t) next_t_ = state.t + interval_s_;
  if (!paths_.empty() && paths_[0].size() >= static_cast<std::size_t>(max_points_)) {
    // Keep samples 0, 2, 4, ...: the kept ones are evenly spaced at twice the interval.
    for (auto& p : paths_) {
      std::size_t k = 0;
      for (std::size_t i = 0; i < p.size(); i += 2) p[k++] = p[i];
      p.resize(k);
    }
    interval_s_ *= 2.0;
  }
}

RgbaImage draw_paths_plot(const WorldSpec& spec, const PathRecorder& paths, int width, int height) {
  width = std::clamp(width, 64, 8192);
  height = std::clamp(height, 64, 8192);
  RgbaImage img;
  img.resize(width, height);
  const Rgba white{255, 255, 255, 255}, obstacle_fill{200, 203, 210, 255},
      obstacle_edge{120, 124, 132, 255};
  raster::fill(img, white);
  const int scale_text = std::max(1, std::min(width, height) / 400);
  ChartSpec cs;
  cs.x_label = "x [m]";
  cs.y_label = "y [m]";
  cs.x_hi = std::max(spec.arena.size.x(), 1e-3);
  cs.y_hi = std::max(spec.arena.size.y(), 1e-3);
  cs.equal_aspect = true;
  cs.text_scale = scale_text;
  cs.background = {250, 250, 248, 255};  // the arena
  Chart chart(img, {0, 0, width, height}, cs);

  // Obstacles at their start positions, then the arena outline over them.
  for (const ObstacleSpec& o : spec.obstacles) {
    const std::vector<Eigen::Vector2d> poly = footprint(spec, o);
    chart.polygon(poly, obstacle_fill);
    chart.polyline(poly, {obstacle_edge, 1}, true);
  }
  chart.frame();

  // Paths, then start (circle) and goal (cross) markers on top.
  const int thick = std::max(2, scale_text + 1);
  const int nd = std::min(paths.drones(), static_cast<int>(spec.drones.size()));
  std::vector<Eigen::Vector2d> xy;
  for (int d = 0; d < nd; ++d) {
    xy.clear();
    for (const Vec3& p : paths.path(d)) xy.emplace_back(p.x(), p.y());
    chart.polyline(
        xy, {to_color(community_color(spec.drones[static_cast<std::size_t>(d)].community)), thick});
  }
  for (const DroneSpec& ds : spec.drones) {
    const Rgba c = to_color(0.75f * community_color(ds.community));
    chart.marker({ds.start_W.x(), ds.start_W.y()}, {c, 1, 0.0, Marker::Circle, 3 * scale_text + 1});
    chart.marker({ds.goal_W.x(), ds.goal_W.y()}, {c, 1, 0.0, Marker::Cross, 4 * scale_text + 1});
  }
  return img;
}

void write_paths_plot(const std::string& path, const WorldSpec& spec, const PathRecorder& paths,
                      int width, int height) {
  write_png(path, draw_paths_plot(spec, paths, width, height), 6);
}

}  // namespace cmasim::render
