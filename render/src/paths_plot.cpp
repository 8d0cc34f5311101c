// Top-down paths plot, drawn into a raster: x_W right, y_W up, metres on both axes.
#include "cmasim/render/paths_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cmasim/render/bitmap_font.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "cmasim/render/renderer.hpp"
#include "raster.hpp"

namespace cmasim::render {
namespace {

constexpr std::size_t kMaxPointsTotal = 4'000'000;  // ~96 MB of Vec3 at most

raster::Color to_color(const Eigen::Vector3f& c) {
  auto b = [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return {b(c.x()), b(c.y()), b(c.z()), 255};
}

// A "nice" tick step (1, 2 or 5 times a power of ten) giving at most ~8 intervals over `span`.
double tick_step(double span) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / 8.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < 0.5 * step) v = 0.0;  // never "-0"
  char buf[32];
  if (step >= 1.0) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    const int digits = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 1, 6);
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  }
  return std::string(buf);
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
  const raster::Color white{255, 255, 255, 255}, black{30, 30, 30, 255}, grid{228, 228, 228, 255},
      obstacle_fill{200, 203, 210, 255}, obstacle_edge{120, 124, 132, 255},
      arena_fill{250, 250, 248, 255};
  raster::fill(img, white);
  const int scale_text = std::max(1, std::min(width, height) / 400);
  const int ml = 12 + text_width("-0000", scale_text) + 8, mr = 20, mt = 20 + 10 * scale_text,
            mb = 24 + 20 * scale_text;
  const double sx = std::max(spec.arena.size.x(), 1e-3), sy = std::max(spec.arena.size.y(), 1e-3);
  const double ppm = std::max(1e-6, std::min((width - ml - mr) / sx, (height - mt - mb) / sy));
  const double ox = ml, oy = height - mb;  // pixel of the world origin
  auto px = [&](double x) { return ox + x * ppm; };
  auto py = [&](double y) { return oy - y * ppm; };

  // Arena, grid and ticks.
  raster::fill_rect(img, static_cast<int>(px(0)), static_cast<int>(py(sy)),
                    static_cast<int>(px(sx)), static_cast<int>(py(0)), arena_fill);
  const double step = tick_step(std::max(sx, sy));
  const int tick_len = 5 * scale_text;
  for (int i = 0; i * step <= sx + 1e-9; ++i) {
    const double x = i * step;
    raster::line(img, px(x), py(0), px(x), py(sy), grid);
    raster::line(img, px(x), py(0), px(x), py(0) + tick_len, black);
    const std::string label = tick_label(x, step);
    draw_text(img, static_cast<int>(px(x)) - text_width(label, scale_text) / 2,
              static_cast<int>(py(0)) + tick_len + 3, label, black, scale_text);
  }
  for (int j = 0; j * step <= sy + 1e-9; ++j) {
    const double y = j * step;
    raster::line(img, px(0), py(y), px(sx), py(y), grid);
    raster::line(img, px(0) - tick_len, py(y), px(0), py(y), black);
    const std::string label = tick_label(y, step);
    draw_text(img, static_cast<int>(px(0)) - tick_len - 4 - text_width(label, scale_text),
              static_cast<int>(py(y)) - kGlyphHeight * scale_text / 2, label, black, scale_text);
  }
  draw_text(img, static_cast<int>(px(0.5 * sx)) - text_width("x [m]", scale_text) / 2,
            height - 6 - kGlyphHeight * scale_text, "x [m]", black, scale_text);
  draw_text(img, 6, static_cast<int>(py(sy)) - 8 - kGlyphHeight * scale_text, "y [m]", black,
            scale_text);

  // Obstacles at their start positions.
  for (const ObstacleSpec& o : spec.obstacles) {
    std::vector<Eigen::Vector2d> poly = footprint(spec, o);
    for (auto& p : poly) p = Eigen::Vector2d(px(p.x()), py(p.y()));
    raster::fill_polygon(img, poly, obstacle_fill);
    raster::polygon_outline(img, poly, obstacle_edge);
  }
  raster::polygon_outline(img, {{px(0), py(0)}, {px(sx), py(0)}, {px(sx), py(sy)}, {px(0), py(sy)}},
                          black);

  // Paths, then start and goal markers on top.
  const int thick = std::max(2, scale_text + 1);
  const int nd = std::min(paths.drones(), static_cast<int>(spec.drones.size()));
  for (int d = 0; d < nd; ++d) {
    const auto& path = paths.path(d);
    const raster::Color c =
        to_color(community_color(spec.drones[static_cast<std::size_t>(d)].community));
    for (std::size_t i = 1; i < path.size(); ++i) {
      raster::line(img, px(path[i - 1].x()), py(path[i - 1].y()), px(path[i].x()), py(path[i].y()),
                   c, thick);
    }
  }
  for (std::size_t d = 0; d < spec.drones.size(); ++d) {
    const DroneSpec& ds = spec.drones[d];
    const raster::Color c = to_color(0.75f * community_color(ds.community));
    raster::circle(img, px(ds.start_W.x()), py(ds.start_W.y()), 3.0 * scale_text + 1, c, 1);
    const double g = 4.0 * scale_text + 1;
    raster::line(img, px(ds.goal_W.x()) - g, py(ds.goal_W.y()) - g, px(ds.goal_W.x()) + g,
                 py(ds.goal_W.y()) + g, c, 1);
    raster::line(img, px(ds.goal_W.x()) - g, py(ds.goal_W.y()) + g, px(ds.goal_W.x()) + g,
                 py(ds.goal_W.y()) - g, c, 1);
  }
  return img;
}

void write_paths_plot(const std::string& path, const WorldSpec& spec, const PathRecorder& paths,
                      int width, int height) {
  write_png(path, draw_paths_plot(spec, paths, width, height), 6);
}

}  // namespace cmasim::render
