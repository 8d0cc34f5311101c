#include "cmasim/stress/trial_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "cmasim/planner/config.hpp"
#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/rng.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim::stress {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Sum of the obstacles' bounding-sphere volumes, as a share of the arena: low enough that the
// loader's rejection placement always succeeds, high enough for dense collisions.
constexpr double kMaxVolumeFraction = 0.12;
constexpr int kMaxAttempts = 16;

struct Draw {
  Xoshiro256 rng;
  double u(double lo, double hi) { return rng.uniform(lo, hi); }
  // Log-uniform in [lo, hi]: every order of magnitude equally likely.
  double log_u(double lo, double hi) { return lo * std::exp(u(0.0, 1.0) * std::log(hi / lo)); }
  int integer(int lo, int hi) {  // uniform in [lo, hi]
    return lo + static_cast<int>(rng.next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return rng.uniform01() < p; }
  template <typename T, std::size_t N>
  const T& pick(const std::array<T, N>& items) {
    return items[rng.next() % N];
  }
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string vec(double x, double y, double z) {
  return "[" + num(x) + ", " + num(y) + ", " + num(z) + "]";
}
std::string range(double lo, double hi) {
  return "[" + num(lo) + ", " + num(hi) + "]";
}

// An axis-aligned region kept free of explicit obstacles (community start and goal grids).
struct Box {
  double lo[3], hi[3];
  bool overlaps(const Box& o) const {
    for (int k = 0; k < 3; ++k)
      if (hi[k] <= o.lo[k] || o.hi[k] <= lo[k]) return false;
    return true;
  }
};

struct Model {
  const char* name;
  double bounding_radius;  // [m], an upper bound of the shipped model's (collision box)
};
constexpr std::array<Model, 2> kModels = {Model{"crazyflie2", 0.0613}, Model{"quad1kg", 0.3734}};

struct World {
  double size[3];
  double rate_hz;
  std::vector<Box> reserved;  // drone grids and explicit obstacles
  std::string obstacles, communities, planner;
  int n_obstacles = 0, n_drones = 0;
};

// A box of half-size `half` centred somewhere in the arena, clear of everything reserved.
bool place(Draw& d, World& w, const double half[3], double centre[3]) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    Box b;
    bool fits = true;
    for (int k = 0; k < 3; ++k) {
      const double lo = half[k] + 0.01, hi = w.size[k] - half[k] - 0.01;
      if (lo >= hi) fits = false;
      centre[k] = fits ? d.u(lo, hi) : 0.0;
      b.lo[k] = centre[k] - half[k];
      b.hi[k] = centre[k] + half[k];
    }
    if (!fits) return false;
    if (std::none_of(w.reserved.begin(), w.reserved.end(),
                     [&](const Box& r) { return r.overlaps(b); })) {
      w.reserved.push_back(b);
      return true;
    }
  }
  return false;
}

// Communities: grids of drones with random starts and goals and any planner.
void add_communities(Draw& d, World& w, int total) {
  const int n_communities = std::min(total, d.integer(1, 4));
  const auto planners = planner::planner_type_names();
  for (int c = 0; c < n_communities; ++c) {
    const int count =
        c + 1 == n_communities ? total - w.n_drones : std::max(1, total / n_communities);
    const Model& m = d.chance(0.8) ? kModels[0] : kModels[1];
    const double spacing = 2.0 * m.bounding_radius + d.u(0.1, 0.4);
    int cols = 1;
    while (cols * cols < count) ++cols;
    const int rows = (count + cols - 1) / cols;
    const double margin = m.bounding_radius + 0.05;
    const double half[3] = {0.5 * (cols - 1) * spacing + margin,
                            0.5 * (rows - 1) * spacing + margin, margin};
    double start[3], goal[3];
    if (!place(d, w, half, start) || !place(d, w, half, goal)) continue;  // no room: skip it
    // The first member sits at the grid's low corner.
    const double dx = 0.5 * (cols - 1) * spacing, dy = 0.5 * (rows - 1) * spacing;
    const std::string_view type = planners[d.rng.next() % planners.size()];
    w.communities += "  - {name: c" + std::to_string(c) + ", model: " + m.name +
                     ", count: " + std::to_string(count) + ", spacing: " + num(spacing) +
                     ",\n     start: " + vec(start[0] - dx, start[1] - dy, start[2]) +
                     ", goal: " + vec(goal[0] - dx, goal[1] - dy, goal[2]) +
                     ", tolerance: 0.25,\n     planner: {type: " + std::string(type) +
                     ", rate: " + num(std::min(w.rate_hz, d.pick(std::array{24.0, 48.0, 60.0}))) +
                     ", vmax: " + num(d.log_u(0.5, 3.0)) + "}}\n";
    w.n_drones += count;
  }
}

// A few explicit obstacles the random blocks cannot make: meshes, static bodies, spinning ones.
void add_explicit_obstacles(Draw& d, World& w, bool zero_g, double max_half) {
  const int n = d.chance(0.5) ? d.integer(1, 4) : 0;
  static constexpr std::array<const char*, 4> kShapes = {"sphere", "box", "cylinder", "mesh"};
  for (int i = 0; i < n; ++i) {
    const std::string shape = d.pick(kShapes);
    const double a = d.log_u(0.1, max_half);
    // A cube that holds the shape in any orientation: its bounding sphere's radius.
    const double r = shape == "box" ? 1.5 * a : a;
    const double half[3] = {r, r, r};
    double p[3];
    if (!place(d, w, half, p)) return;
    std::string line = "  - {shape: " + shape;
    if (shape == "sphere") line += ", radius: " + num(a);
    if (shape == "box") line += ", size: " + vec(2 * a, d.u(0.5, 1.0) * 2 * a, d.u(0.5, 1.0) * a);
    if (shape == "cylinder") line += ", radius: " + num(0.7 * a) + ", height: " + num(1.4 * a);
    // The shipped crate is a unit cube about its origin; its half-diagonal must fit in `a`.
    if (shape == "mesh") line += ", file: models/meshes/crate.obj, scale: " + num(1.1 * a);
    line += ", position: " + vec(p[0], p[1], p[2]);
    line += ", orientation_deg: " + vec(d.u(-180, 180), d.u(-90, 90), d.u(-180, 180));
    if (d.chance(0.3)) {
      line += ", mass: 0";  // static
    } else {
      const double speed = d.log_u(0.1, 10.0);
      line += ", mass: " + num(d.log_u(0.1, 100.0)) +
              ", velocity: " + vec(d.u(-1, 1) * speed, d.u(-1, 1) * speed, d.u(-1, 1) * speed) +
              ", angular_velocity: " + vec(d.u(-5, 5), d.u(-5, 5), d.u(-5, 5));
      if (!zero_g && d.chance(0.5)) line += ", gravity: true";
    }
    w.obstacles += line + "}\n";
    ++w.n_obstacles;
  }
}

// Random blocks: every shape, sizes, masses and speeds over their whole ranges.
void add_random_blocks(Draw& d, World& w, const GeneratorRanges& g, bool zero_g, int total,
                       double max_r) {
  static constexpr std::array<const char*, 3> kShapes = {"sphere", "box", "cylinder"};
  const double volume_budget = kMaxVolumeFraction * w.size[0] * w.size[1] * w.size[2];
  double volume_used = 0.0;
  const int n_blocks = d.integer(1, 3);
  for (int b = 0; b < n_blocks && w.n_obstacles < total; ++b) {
    const std::string shape = d.pick(kShapes);
    const double r_lo = d.log_u(g.min_radius, max_r);
    const double r_hi = std::min(max_r, r_lo * d.log_u(1.0, 3.0));
    // Bounding radius of the largest body the block can draw.
    double bound = r_hi;
    std::string dims;
    if (shape == "sphere") dims = "radius: " + range(r_lo, r_hi);
    if (shape == "box") {
      dims = "size: " + range(r_lo, r_hi);  // full sides
      bound = 0.5 * std::sqrt(3.0) * r_hi;
    }
    if (shape == "cylinder") {
      dims = "radius: " + range(0.5 * r_lo, 0.5 * r_hi) + ", height: " + range(r_lo, r_hi);
      bound = std::sqrt(0.25 * r_hi * r_hi + 0.25 * r_hi * r_hi);
    }
    const double body_volume = 4.0 / 3.0 * kPi * bound * bound * bound;
    const int want =
        b + 1 == n_blocks ? total - w.n_obstacles : d.integer(1, total - w.n_obstacles);
    const int count = std::min(want, static_cast<int>((volume_budget - volume_used) / body_volume));
    if (count <= 0) continue;
    volume_used += count * body_volume;
    const double m_lo = d.log_u(g.min_mass, g.max_mass);
    const double v_hi = d.log_u(0.1, g.max_speed);
    const double v_lo = d.chance(0.5) ? 0.0 : 0.5 * v_hi;
    std::string block = "  - {random: {count: " + std::to_string(count) + ", shape: " + shape +
                        ", " + dims + ", mass: " + range(m_lo, 2.0 * m_lo) +
                        ", speed: " + range(v_lo, v_hi);
    if (!zero_g && d.chance(0.5)) block += ", gravity: true";
    w.obstacles += block + "}}\n";
    w.n_obstacles += count;
  }
}

std::string draw_world(Draw& d, const GeneratorRanges& g, std::uint64_t seed) {
  World w;
  // A third of the trials are obstacle gases without gravity, where energy and momentum have
  // closed-form checks; a sixth are gases with gravity; the rest carry drones.
  const double kind = d.u(0.0, 1.0);
  const bool with_drones = kind >= 0.5;
  const bool zero_g = kind < 0.33 || (with_drones && d.chance(0.5));
  w.rate_hz = d.chance(0.7) ? 240.0 : d.pick(std::array{120.0, 480.0});
  w.size[0] = d.log_u(2.0, 40.0);
  w.size[1] = d.log_u(2.0, 40.0);
  w.size[2] = d.log_u(2.0, 20.0);
  const double min_side = std::min({w.size[0], w.size[1], w.size[2]});
  const double max_r = std::min(g.max_radius, 0.2 * min_side);

  if (with_drones)
    add_communities(d, w,
                    d.chance(0.2) ? 1 : static_cast<int>(std::lround(d.log_u(1.0, g.max_drones))));
  const int total_obstacles =
      d.chance(0.05) ? 0 : static_cast<int>(std::lround(d.log_u(1.0, g.max_obstacles)));
  add_explicit_obstacles(d, w, zero_g, 0.5 * max_r);
  if (total_obstacles > w.n_obstacles) add_random_blocks(d, w, g, zero_g, total_obstacles, max_r);

  // Duration: a fixed budget of body-steps, so big worlds run shorter.
  const double bodies = 1.0 + w.n_obstacles + w.n_drones;
  const double duration =
      std::clamp(std::round(10.0 * g.body_step_budget / (bodies * w.rate_hz)) / 10.0,
                 g.min_duration, g.max_duration);

  std::string y = "# cmasim stress trial (generated; `cmasim run` reproduces it)\n";
  y += "name: stress_" + std::to_string(seed) + "\n";
  y += "seed: " + std::to_string(seed) + "\n";
  y += "duration: " + num(duration) + "\n";
  y += "physics: {rate: " + num(w.rate_hz) + "}\n";
  y += "arena: {size: " + vec(w.size[0], w.size[1], w.size[2]) + "}\n";
  y += "record: {rate: 20}\n";
  if (!w.obstacles.empty()) y += "obstacles:\n" + w.obstacles;
  if (!w.communities.empty()) y += "communities:\n" + w.communities;
  return y;
}

}  // namespace

std::uint64_t trial_seed(std::uint64_t campaign_seed, int index) {
  std::uint64_t s = campaign_seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index);
  splitmix64(s);
  // Keep seeds below 2^53 so every tool that reads JSON numbers as doubles sees them exactly.
  return splitmix64(s) >> 11;
}

TrialWorld generate_trial(std::uint64_t campaign_seed, int index, const GeneratorRanges& ranges) {
  TrialWorld t;
  t.index = index;
  t.seed = trial_seed(campaign_seed, index);
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Draw d{Xoshiro256(t.seed, 0x73747265737300ull + static_cast<std::uint64_t>(attempt))};
    t.yaml = draw_world(d, ranges, t.seed);
    // Warnings too (e.g. a body reaching into a wall): a generated world must be clean.
    Diagnostics diag;
    if (load_world_text(t.yaml, "stress", default_world_base_dir(), {}, diag) && diag.all().empty())
      return t;
  }
  // Unreachable with the ranges above (tested); a world file that does not load would be
  // reported by the trial runner as a generator failure, not silently skipped.
  return t;
}

}  // namespace cmasim::stress
