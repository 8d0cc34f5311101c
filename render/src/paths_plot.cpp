// Top-down paths plot, drawn with Cairo: x_W right, y_W up, metres on both axes.
#include "cmasim/render/paths_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cairo_canvas.hpp"
#include "cmasim/render/chart.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "cmasim/render/renderer.hpp"
#include "contact_marks.hpp"

namespace cmasim::render {
namespace {

constexpr std::size_t kMaxPointsTotal = 4'000'000;  // ~96 MB of Vec3 at most

// Convex hull (monotone chain), counter-clockwise, no repeated first point.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Points whose convex hull is the obstacle's footprint in the xy plane at pose (p, q).
std::vector<Eigen::Vector2d> footprint(const WorldSpec& spec, const ObstacleSpec& o, const Vec3& p,
                                       const Quat& q) {
  std::vector<Vec3> local;
  switch (o.shape) {
    case ShapeKind::Sphere: {
      // A sphere's footprint is the same circle in any orientation.
      std::vector<Eigen::Vector2d> out;
      for (int i = 0; i < 64; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 64;
        out.emplace_back(p.x() + o.radius * std::cos(a), p.y() + o.radius * std::sin(a));
      }
      return out;
    }
    case ShapeKind::Cylinder:
      for (int i = 0; i < 48; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 48;
        for (double z : {-0.5 * o.height, 0.5 * o.height})
          local.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), z);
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
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  std::vector<Eigen::Vector2d> out;
  out.reserve(local.size());
  for (const Vec3& l : local) {
    const Vec3 w = p + R * l;
    out.emplace_back(w.x(), w.y());
  }
  return convex_hull(std::move(out));
}

struct Rgb {
  double r, g, b;
};
Rgb community_rgb(int c) {
  const Eigen::Vector3f v = community_color(c);
  return {v.x(), v.y(), v.z()};
}

// The plot's data-to-pixel mapping.
struct View {
  double x0, y0, ppm, ay;  // pixel of the arena's (0, ay) corner, pixels per metre, arena y size
  double px(double x) const { return x0 + x * ppm; }
  double py(double y) const { return y0 + (ay - y) * ppm; }
};

void path_of(cairo_t* cr, const View& v, const std::vector<Eigen::Vector2d>& poly, bool closed) {
  cairo_new_path(cr);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, v.px(poly[i].x()), v.py(poly[i].y()));
    else
      cairo_line_to(cr, v.px(poly[i].x()), v.py(poly[i].y()));
  }
  if (closed) cairo_close_path(cr);
}

std::string format_duration(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", s);
  return b;
}

}  // namespace

PathRecorder::PathRecorder(double interval_s, int max_points_per_drone)
    : interval_s_(interval_s > 0.0 ? interval_s : 0.05),
      max_points_(std::max(max_points_per_drone, 16)) {}

void PathRecorder::on_start(const WorldSpec& spec, const SimState& state) {
  const std::size_t n = spec.drones.size(), no = spec.obstacles.size();
  if (n + no > 0) {
    max_points_ = static_cast<int>(std::clamp<std::size_t>(
        std::min<std::size_t>(static_cast<std::size_t>(max_points_), kMaxPointsTotal / (n + no)),
        16, static_cast<std::size_t>(max_points_)));
  }
  paths_.assign(n, {});
  obstacle_paths_.assign(no, {});
  final_obstacles_ = state.obstacles;
  // Preallocate when that is cheap; otherwise growth is amortised (an output artefact).
  const bool prealloc = (n + no) * static_cast<std::size_t>(max_points_) <= kMaxPointsTotal / 4;
  for (auto* group : {&paths_, &obstacle_paths_})
    for (auto& p : *group) p.reserve(prealloc ? static_cast<std::size_t>(max_points_) + 1 : 64);
  contacts_.clear();
  contacts_.reserve(std::min<std::size_t>(kMaxContacts, 64 * (n + 1)));
  std::fill(std::begin(contact_count_), std::end(contact_count_), 0);
  next_t_ = state.t;
  sample(state);
}

void PathRecorder::on_step(const WorldSpec& /*spec*/, const SimState& state) {
  for (const ContactEvent& e : state.new_contacts) {
    const auto mark = [&](int d) {
      if (d >= 0 && static_cast<std::size_t>(d) < state.drones.size() &&
          contacts_.size() < kMaxContacts)
        contacts_.push_back({state.drones[static_cast<std::size_t>(d)].p_WB, e.kind});
    };
    if (e.kind == ContactKind::DroneObstacle || e.kind == ContactKind::DroneArena) {
      mark(e.a);
    } else if (e.kind == ContactKind::DroneDrone) {
      mark(e.a);
      mark(e.b);
    } else {
      continue;  // obstacles among themselves: their tracks show it
    }
    ++contact_count_[static_cast<std::size_t>(e.kind)];
  }
  if (state.t + 1e-9 >= next_t_) sample(state);
}

void PathRecorder::on_finish(const WorldSpec& /*spec*/, const SimState& state, bool /*complete*/) {
  // The final positions, so every path ends where its body stopped.
  const std::size_t n = std::min(paths_.size(), state.drones.size());
  for (std::size_t d = 0; d < n; ++d) {
    if (paths_[d].empty() || paths_[d].back() != state.drones[d].p_WB) {
      paths_[d].push_back(state.drones[d].p_WB);
    }
  }
  const std::size_t no = std::min(obstacle_paths_.size(), state.obstacles.size());
  for (std::size_t o = 0; o < no; ++o) {
    if (obstacle_paths_[o].empty() || obstacle_paths_[o].back() != state.obstacles[o].p_WO)
      obstacle_paths_[o].push_back(state.obstacles[o].p_WO);
  }
  if (final_obstacles_.size() == state.obstacles.size()) final_obstacles_ = state.obstacles;
  end_t_ = state.t;
}

void PathRecorder::sample(const SimState& state) {
  const std::size_t n = std::min(paths_.size(), state.drones.size());
  for (std::size_t d = 0; d < n; ++d) paths_[d].push_back(state.drones[d].p_WB);
  const std::size_t no = std::min(obstacle_paths_.size(), state.obstacles.size());
  for (std::size_t o = 0; o < no; ++o) obstacle_paths_[o].push_back(state.obstacles[o].p_WO);
  if (final_obstacles_.size() == state.obstacles.size()) final_obstacles_ = state.obstacles;
  end_t_ = state.t;
  next_t_ += interval_s_;
  if (next_t_ <= state.t) next_t_ = state.t + interval_s_;
  const std::size_t held = !paths_.empty()            ? paths_[0].size()
                           : !obstacle_paths_.empty() ? obstacle_paths_[0].size()
                                                      : 0;
  if (held >= static_cast<std::size_t>(max_points_)) {
    // Keep samples 0, 2, 4, ...: the kept ones are evenly spaced at twice the interval.
    for (auto* group : {&paths_, &obstacle_paths_}) {
      for (auto& p : *group) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < p.size(); i += 2) p[k++] = p[i];
        p.resize(k);
      }
    }
    interval_s_ *= 2.0;
  }
}

RgbaImage draw_paths_plot(const WorldSpec& spec, const PathRecorder& paths, int width, int height) {
  width = std::clamp(width, 64, 8192);
  height = std::clamp(height, 64, 8192);
  const double s = std::min(width, height) / 800.0;  // 1 at the default size
  const double text = std::max(9.0, 13.0 * s), title_size = std::max(11.0, 19.0 * s);

  // Layout: title on top, legend in a column at the right, axes' labels left and below.
  const double top = 3.2 * title_size, left = 5.2 * text, bottom = 3.6 * text;
  const double legend_w = std::max(120.0, 200.0 * s);
  const double aw = std::max(spec.arena.size.x(), 1e-3), ah = std::max(spec.arena.size.y(), 1e-3);
  const double room_w = std::max(10.0, width - left - legend_w - 2.0 * text);
  const double room_h = std::max(10.0, height - top - bottom);
  const double ppm = std::min(room_w / aw, room_h / ah);
  const View v{std::round(left) + 0.5, std::round(top) + 0.5, ppm, ah};
  // An arena wider than the room left for it leaves rows unused below: the image ends at the
  // axis labels (or the legend, if that is longer).
  const double legend_h = (10.0 + static_cast<double>(spec.communities.size())) * 1.6 * text;
  height = std::min(
      height,
      static_cast<int>(std::ceil(std::max(top + ah * ppm + bottom, top + legend_h) + 0.8 * text)));
  RgbaImage img;
  img.resize(width, height);
  std::fill(img.rgba.begin(), img.rgba.end(), std::uint8_t{255});
  CairoCanvas canvas(img);
  cairo_t* cr = canvas.cr();

  // Title: world, seed, planners, simulated time.
  std::string planners;
  for (const CommunitySpec& c : spec.communities) {
    const std::string p(planner_name(c));
    if (planners.find(p) == std::string::npos) planners += (planners.empty() ? "" : ", ") + p;
  }
  std::string title = spec.name + "  \u00b7  seed " + std::to_string(spec.seed);
  if (!planners.empty()) title += "  \u00b7  " + planners;
  title += "  \u00b7  " + format_duration(paths.end_time());
  canvas.font(title_size, true);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, left, 1.6 * title_size);
  canvas.show_text(title);
  canvas.font(text, false);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  const std::string sub = std::to_string(spec.drones.size()) + " drones, " +
                          std::to_string(spec.obstacles.size()) +
                          " obstacles; top view, x_W right, y_W up";
  cairo_move_to(cr, left, 1.6 * title_size + 1.4 * text);
  cairo_show_text(cr, sub.c_str());

  // The arena, its metre grid, ticks and labels.
  cairo_set_source_rgb(cr, 0.98, 0.98, 0.972);
  cairo_rectangle(cr, v.px(0), v.py(ah), aw * ppm, ah * ppm);
  cairo_fill(cr);
  const double step_x = tick_step(aw, 10), step_y = tick_step(ah, 10);
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.89, 0.89, 0.89);
  for (double x = step_x; x < aw - 1e-9; x += step_x) {
    cairo_move_to(cr, std::round(v.px(x)) + 0.5, v.py(0));
    cairo_line_to(cr, std::round(v.px(x)) + 0.5, v.py(ah));
  }
  for (double y = step_y; y < ah - 1e-9; y += step_y) {
    cairo_move_to(cr, v.px(0), std::round(v.py(y)) + 0.5);
    cairo_line_to(cr, v.px(aw), std::round(v.py(y)) + 0.5);
  }
  cairo_stroke(cr);
  canvas.font(text, false);
  cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
  cairo_text_extents_t e;
  for (double x = 0; x <= aw + 1e-9; x += step_x) {
    const std::string l = tick_label(x, step_x);
    cairo_text_extents(cr, l.c_str(), &e);
    cairo_move_to(cr, v.px(x) - e.x_advance / 2, v.py(0) + 1.5 * text);
    cairo_show_text(cr, l.c_str());
    cairo_move_to(cr, std::round(v.px(x)) + 0.5, v.py(0));
    cairo_line_to(cr, std::round(v.px(x)) + 0.5, v.py(0) + 0.4 * text);
  }
  for (double y = 0; y <= ah + 1e-9; y += step_y) {
    const std::string l = tick_label(y, step_y);
    cairo_text_extents(cr, l.c_str(), &e);
    cairo_move_to(cr, v.px(0) - e.x_advance - 0.7 * text, v.py(y) + 0.35 * text);
    cairo_show_text(cr, l.c_str());
    cairo_move_to(cr, v.px(0), std::round(v.py(y)) + 0.5);
    cairo_line_to(cr, v.px(0) - 0.4 * text, std::round(v.py(y)) + 0.5);
  }
  cairo_stroke(cr);
  cairo_text_extents(cr, "x [m]", &e);
  cairo_move_to(cr, v.px(aw / 2) - e.x_advance / 2, v.py(0) + 3.0 * text);
  cairo_show_text(cr, "x [m]");
  cairo_save(cr);
  cairo_move_to(cr, v.px(0) - 3.6 * text, v.py(ah / 2) + 1.2 * text);
  cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_show_text(cr, "y [m]");
  cairo_restore(cr);

  // Obstacles: moving ones as a faded start footprint and track, then the final footprint.
  const int no = std::min(paths.obstacles(), static_cast<int>(spec.obstacles.size()));
  cairo_save(cr);
  cairo_rectangle(cr, v.px(0), v.py(ah), aw * ppm, ah * ppm);
  cairo_clip(cr);
  for (int i = 0; i < static_cast<int>(spec.obstacles.size()); ++i) {
    const ObstacleSpec& o = spec.obstacles[static_cast<std::size_t>(i)];
    const bool moving = i < no && paths.obstacle_path(i).size() > 1 &&
                        (paths.obstacle_path(i).back() - o.p_WO).norm() > 1e-3;
    if (!moving) continue;
    path_of(cr, v, footprint(spec, o, o.p_WO, o.q_WO), true);
    cairo_set_source_rgba(cr, 0.47, 0.49, 0.53, 0.10);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0.47, 0.49, 0.53, 0.35);
    cairo_set_line_width(cr, 1.0);
    const double dash[] = {4.0 * s + 1, 3.0 * s + 1};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    std::vector<Eigen::Vector2d> track;
    for (const Vec3& p : paths.obstacle_path(i)) track.emplace_back(p.x(), p.y());
    path_of(cr, v, track, false);
    cairo_set_source_rgba(cr, 0.47, 0.49, 0.53, 0.35);
    cairo_set_line_width(cr, std::max(1.0, 1.6 * s));
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    // Still one stroke a track with fast anti-aliasing, so a translucent track never darkens
    // where it crosses itself.
    if (no >= kDenseLines) cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);  // as LineStyle's
    cairo_stroke(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  }
  for (int i = 0; i < static_cast<int>(spec.obstacles.size()); ++i) {
    const ObstacleSpec& o = spec.obstacles[static_cast<std::size_t>(i)];
    const bool have_final = i < no && paths.obstacles() == static_cast<int>(spec.obstacles.size());
    const Vec3 p = have_final ? paths.final_obstacle(i).p_WO : o.p_WO;
    const Quat q = have_final ? paths.final_obstacle(i).q_WO : o.q_WO;
    path_of(cr, v, footprint(spec, o, p, q), true);
    cairo_set_source_rgb(cr, 200 / 255.0, 203 / 255.0, 210 / 255.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 120 / 255.0, 124 / 255.0, 132 / 255.0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }

  // Paths, then start (circle) and goal (cross) markers on top.
  const int nd = std::min(paths.drones(), static_cast<int>(spec.drones.size()));
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (nd >= kDenseLines) cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);  // as LineStyle's
  const double path_w = std::max(3.0, 3.0 * s);
  for (int d = 0; d < nd; ++d) {
    std::vector<Eigen::Vector2d> xy;
    for (const Vec3& p : paths.path(d)) xy.emplace_back(p.x(), p.y());
    path_of(cr, v, xy, false);
    const Rgb c = community_rgb(spec.drones[static_cast<std::size_t>(d)].community);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, path_w);
    cairo_stroke(cr);
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  for (const DroneSpec& ds : spec.drones) {
    const Rgb c = community_rgb(ds.community);
    cairo_set_source_rgb(cr, 0.75 * c.r, 0.75 * c.g, 0.75 * c.b);
    cairo_set_line_width(cr, std::max(1.2, 1.5 * s));
    cairo_new_path(cr);
    cairo_arc(cr, v.px(ds.start_W.x()), v.py(ds.start_W.y()), 4.5 * s + 1, 0, 2 * std::numbers::pi);
    cairo_stroke(cr);
    const double r = 5.0 * s + 1, gx = v.px(ds.goal_W.x()), gy = v.py(ds.goal_W.y());
    cairo_move_to(cr, gx - r, gy - r);
    cairo_line_to(cr, gx + r, gy + r);
    cairo_move_to(cr, gx - r, gy + r);
    cairo_line_to(cr, gx + r, gy - r);
    cairo_stroke(cr);
  }
  // Contacts on top of everything, the kinds in reverse order of kDroneContactKinds so that
  // drone-obstacle ones are on top of the drone-drone ones a packed flock starts by the
  // thousand: a cross with a white edge (obstacle, arena), a small dot (drone-drone).
  const double mark = 4.0 * s + 1.0;
  const auto contact_mark = [&](double x, double y, ContactKind k) {
    const Rgba c = contact_color(k);
    cairo_new_path(cr);
    if (k == ContactKind::DroneDrone) {
      // Translucent, so that the path under a run of them still shows.
      cairo_arc(cr, x, y, 0.4 * mark, 0, 2 * std::numbers::pi);
      cairo_set_source_rgba(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 0.55);
      cairo_fill(cr);
      return;
    }
    cairo_move_to(cr, x - mark, y - mark);
    cairo_line_to(cr, x + mark, y + mark);
    cairo_move_to(cr, x - mark, y + mark);
    cairo_line_to(cr, x + mark, y - mark);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, std::max(3.5, 4.0 * s));
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    cairo_set_line_width(cr, std::max(1.5, 2.0 * s));
    cairo_stroke(cr);
  };
  for (int pass = 2; pass >= 0; --pass)
    for (const PathRecorder::Contact& c : paths.contacts())
      if (c.kind == kDroneContactKinds[pass])
        contact_mark(v.px(c.p_W.x()), v.py(c.p_W.y()), c.kind);
  cairo_restore(cr);

  // The arena's outline over everything inside it.
  cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
  cairo_set_line_width(cr, std::max(1.0, std::round(1.5 * s)));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  cairo_rectangle(cr, std::round(v.px(0)) + 0.5, std::round(v.py(ah)) + 0.5, std::round(aw * ppm),
                  std::round(ah * ppm));
  cairo_stroke(cr);

  // Legend: communities (name, members, planner), then the obstacle marks.
  const double lx = v.px(aw) + 1.8 * text, row = 1.6 * text;
  double ly = v.py(ah) + 0.6 * text;
  const auto heading = [&](const char* label) {  // a bold row, then regular text again
    canvas.font(text, true);
    cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
    cairo_move_to(cr, lx, ly + 0.9 * text);
    cairo_show_text(cr, label);
    ly += row;
    canvas.font(text, false);
  };
  heading("communities");
  for (std::size_t c = 0; c < spec.communities.size() && ly < height - row; ++c) {
    const Rgb col = community_rgb(static_cast<int>(c));
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    cairo_set_line_width(cr, path_w);
    cairo_move_to(cr, lx, ly + 0.55 * text);
    cairo_line_to(cr, lx + 2.0 * text, ly + 0.55 * text);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
    const CommunitySpec& cs = spec.communities[c];
    const std::string label =
        cs.name + " (" + std::to_string(cs.count) + ", " + std::string(planner_name(cs)) + ")";
    cairo_move_to(cr, lx + 2.6 * text, ly + 0.9 * text);
    canvas.show_text(label);
    ly += row;
  }
  ly += 0.5 * row;
  const auto mark_row = [&](const char* label, auto draw) {
    draw(lx, ly);
    cairo_set_source_rgb(cr, 0.12, 0.12, 0.12);
    cairo_move_to(cr, lx + 2.6 * text, ly + 0.9 * text);
    canvas.show_text(label);
    ly += row;
  };
  mark_row("start / goal", [&](double x, double y) {
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr, 1.3);
    cairo_new_path(cr);
    cairo_arc(cr, x + 0.5 * text, y + 0.55 * text, 0.35 * text, 0, 2 * std::numbers::pi);
    cairo_stroke(cr);
    const double r = 0.35 * text, gx = x + 1.6 * text, gy = y + 0.55 * text;
    cairo_move_to(cr, gx - r, gy - r);
    cairo_line_to(cr, gx + r, gy + r);
    cairo_move_to(cr, gx - r, gy + r);
    cairo_line_to(cr, gx + r, gy - r);
    cairo_stroke(cr);
  });
  mark_row("obstacle at the end", [&](double x, double y) {
    cairo_rectangle(cr, x, y + 0.1 * text, 2.0 * text, 0.9 * text);
    cairo_set_source_rgb(cr, 200 / 255.0, 203 / 255.0, 210 / 255.0);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 120 / 255.0, 124 / 255.0, 132 / 255.0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  });
  mark_row("its track and start", [&](double x, double y) {
    cairo_set_source_rgba(cr, 0.47, 0.49, 0.53, 0.45);
    cairo_set_line_width(cr, std::max(1.0, 1.6 * s));
    cairo_move_to(cr, x, y + 0.55 * text);
    cairo_line_to(cr, x + 2.0 * text, y + 0.55 * text);
    cairo_stroke(cr);
  });
  ly += 0.5 * row;
  heading("drone contacts");
  long long contacts_total = 0;
  for (ContactKind k : kDroneContactKinds) {
    const long long n = paths.contact_count(k);
    contacts_total += n;
    if (n == 0) continue;
    const std::string label = std::string(contact_kind_name(k)) + " (" + std::to_string(n) + ")";
    mark_row(label.c_str(),
             [&](double x, double y) { contact_mark(x + 1.0 * text, y + 0.55 * text, k); });
  }
  if (contacts_total == 0) mark_row("none", [](double, double) {});
  canvas.finish();
  return img;
}

void write_paths_plot(const std::string& path, const WorldSpec& spec, const PathRecorder& paths,
                      int width, int height) {
  write_png(path, draw_paths_plot(spec, paths, width, height), kPlotPng);
}

}  // namespace cmasim::render
