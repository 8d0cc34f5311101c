#include "loader/random_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "loader/community_reader.hpp"
#include "loader/rng.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {
namespace {

constexpr std::uint64_t kObstacleStreamTag = 0x6F62737461636C65ull;  // "obstacle"

// Uniform direction on the unit sphere by rejection from the cube (arithmetic and sqrt only,
// so it is bit-identical on every libm).
Vec3 random_direction(Xoshiro256& rng) {
  for (;;) {
    const Vec3 v(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    const double n2 = v.squaredNorm();
    if (n2 > 1e-12 && n2 <= 1.0) return v / std::sqrt(n2);
  }
}

// Distance from p to the segment [a, b].
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double s = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + s * d - p).norm();
}

// Clips the segment [a, b] to the box [lo, hi] (Liang-Barsky); false if it misses the box.
bool clip_to_box(Vec3& a, Vec3& b, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = b - a;
  double s0 = 0.0, s1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double e0 = (lo[k] - a[k]) / d[k], e1 = (hi[k] - a[k]) / d[k];
    if (e0 > e1) std::swap(e0, e1);
    s0 = std::max(s0, e0);
    s1 = std::min(s1, e1);
    if (s0 > s1) return false;
  }
  const Vec3 a0 = a;
  a = a0 + s0 * d;
  b = a0 + s1 * d;
  return true;
}

}  // namespace

StartGuard::StartGuard(const WorldSpec& w) : grid_(1.0), arena_(w.arena.size) {
  double smallest = std::numeric_limits<double>::infinity();
  box_lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
  box_hi_ = -box_lo_;
  centres_.reserve(w.drones.size());
  radii_.reserve(w.drones.size());
  for (const DroneSpec& d : w.drones) {
    const double r = w.models[d.model].bounding_radius() + kSpawnClearance;
    centres_.push_back(d.start_W);
    radii_.push_back(r);
    smallest = std::min(smallest, r);
    max_radius_ = std::max(max_radius_, r);
    box_lo_ = box_lo_.cwiseMin(d.start_W - Vec3::Constant(r));
    box_hi_ = box_hi_.cwiseMax(d.start_W + Vec3::Constant(r));
  }
  if (centres_.empty()) return;
  // As the placement's grid: cells of the smallest sphere's diameter, coarser in a huge arena.
  grid_ = SphereGrid(std::max(2.0 * smallest, w.arena.size.maxCoeff() / 5e5));
  for (std::size_t i = 0; i < centres_.size(); ++i)
    grid_.add(centres_[i], radii_[i], static_cast<int>(i));
}

bool StartGuard::segment_hits(const Vec3& a0, const Vec3& b0, double radius) const {
  ++work_;
  Vec3 a = a0, b = b0;
  const Vec3 grow = Vec3::Constant(radius);
  if (!clip_to_box(a, b, box_lo_ - grow, box_hi_ + grow)) return false;
  // Chunks about as long as the spheres are wide, each queried as its bounding sphere.
  const double chunk = 2.0 * (radius + max_radius_);
  const double length = (b - a).norm();
  const double pieces = std::ceil(length / chunk);
  const auto n = static_cast<std::int64_t>(std::clamp(pieces, 1.0, 1e12));
  for (std::int64_t i = 0; i < n; ++i) {
    // Stop an adversarial query here; the caller's work bound then ends the placement.
    if (work() > kMaxPlacementWork) return true;
    ++work_;
    const Vec3 c0 = a + (b - a) * (static_cast<double>(i) / static_cast<double>(n));
    const Vec3 c1 =
        i + 1 == n ? b : a + (b - a) * (static_cast<double>(i + 1) / static_cast<double>(n));
    const bool hit =
        grid_.any_overlap(0.5 * (c0 + c1), 0.5 * (c1 - c0).norm() + radius, [&](int index) {
          const int k = grid_.id(index);
          return segment_distance(centres_[k], c0, c1) < radius + radii_[k];
        });
    if (hit) return true;
  }
  return false;
}

bool StartGuard::on_course(const Vec3& p0, const Vec3& v, const Vec3& half, double radius) const {
  if (centres_.empty() || v == Vec3::Zero()) return false;
  const double speed = v.norm();
  // Nothing within the whole reach of the path (its length is speed x T, bounces or not).
  const Vec3 gap = (box_lo_ - p0).cwiseMax(p0 - box_hi_).cwiseMax(0.0);
  if (!(gap.norm() < radius + speed * kStartGraceTime)) return false;
  // The centre moves in [lo, hi] on each axis and reflects at its ends.
  const Vec3 lo = half, hi = arena_ - half;
  Vec3 p = p0, u = v, next;
  for (int k = 0; k < 3; ++k) {
    if (!(hi[k] > lo[k])) u[k] = 0.0;  // the obstacle fills the axis: it cannot move along it
    next[k] = u[k] > 0.0   ? (hi[k] - p[k]) / u[k]
              : u[k] < 0.0 ? (lo[k] - p[k]) / u[k]
                           : std::numeric_limits<double>::infinity();
  }
  double t = 0.0;
  for (int piece = 0; piece < kMaxPathPieces; ++piece) {
    const double te = std::min(kStartGraceTime, next.minCoeff());
    Vec3 q = p + u * (te - t);
    if (segment_hits(p, q, radius)) return true;
    if (te >= kStartGraceTime) return false;
    for (int k = 0; k < 3; ++k) {
      if (next[k] != te) continue;
      q[k] = u[k] > 0.0 ? hi[k] : lo[k];
      u[k] = -u[k];
      next[k] = te + (hi[k] - lo[k]) / std::abs(u[k]);
    }
    p = q;
    t = te;
  }
  // More bounces than followed: the rest of the path stays within its length of p.
  ++work_;
  return grid_.find_overlap(p, radius + speed * (kStartGraceTime - t)) >= 0;
}

double max_bounding_radius(const RandomBlock& b) {
  // The largest obstacle the block can draw: every size at the top of its range.
  ObstacleSpec largest;
  largest.shape = b.shape;
  largest.radius = b.radius[1];
  largest.size = Vec3::Constant(b.size[1]);
  largest.height = b.height[1];
  return derive_shape_geometry(largest, {}).bounding_radius;
}

std::string place_random_block(const RandomBlock& b, int block_ordinal, std::uint64_t world_seed,
                               const ArenaSpec& arena, SphereGrid& occupied,
                               const StartGuard& starts, std::vector<ObstacleSpec>& out) {
  Vec3 lo = Vec3::Zero(), hi = arena.size;
  if (b.has_region) {
    lo = lo.cwiseMax(b.region_min);
    hi = hi.cwiseMin(b.region_max);
    if ((lo.array() >= hi.array()).any()) return "the block's region does not intersect the arena";
  }
  Xoshiro256 rng(world_seed ^ (b.seed_offset * 0x9E3779B97F4A7C15ull),
                 kObstacleStreamTag + static_cast<std::uint64_t>(block_ordinal));
  for (int k = 0; k < b.count; ++k) {
    ObstacleSpec o;
    o.shape = b.shape;
    // Every dimension is drawn for every shape, so the stream does not depend on the shape.
    const double radius_draw = rng.uniform(b.radius[0], b.radius[1]);
    const Vec3 size_draw(rng.uniform(b.size[0], b.size[1]), rng.uniform(b.size[0], b.size[1]),
                         rng.uniform(b.size[0], b.size[1]));
    const double height_draw = rng.uniform(b.height[0], b.height[1]);
    if (b.shape != ShapeKind::Box) o.radius = radius_draw;
    if (b.shape == ShapeKind::Box) o.size = size_draw;
    if (b.shape == ShapeKind::Cylinder) o.height = height_draw;
    o.mass = rng.uniform(b.mass[0], b.mass[1]);
    o.v_WO_W = rng.uniform(b.speed[0], b.speed[1]) * random_direction(rng);
    o.gravity = b.gravity;
    o.restitution = b.restitution;
    o.friction = b.friction;
    o.from_random = true;
    o.loc = b.loc;
    o.geometry = derive_shape_geometry(o, {});
    const Vec3 h = o.geometry.half_extents_O;
    const double radius = o.geometry.bounding_radius;
    const Vec3 pmin = lo + h, pmax = hi - h;
    if ((pmin.array() > pmax.array()).any()) {
      return "obstacle " + std::to_string(k + 1) + " of " + std::to_string(b.count) +
             " (half extents " + format_vec3(h) + " m) does not fit in the region " +
             format_vec3(lo) + " to " + format_vec3(hi);
    }
    bool placed = false;
    int on_course = 0;  // free positions refused for the course to a drone's start
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      if (occupied.work() + starts.work() > kMaxPlacementWork) {
        return "placing obstacle " + std::to_string(k + 1) + " of " + std::to_string(b.count) +
               " needs more than " + std::to_string(kMaxPlacementWork) +
               " overlap tests (the region is too crowded, or its courses pass too many drone "
               "starts); lower the count or the sizes, or enlarge the region";
      }
      const Vec3 p(rng.uniform(pmin.x(), pmax.x()), rng.uniform(pmin.y(), pmax.y()),
                   rng.uniform(pmin.z(), pmax.z()));
      if (occupied.find_overlap(p, radius) >= 0) continue;
      if (starts.on_course(p, o.v_WO_W, h, radius)) {
        ++on_course;
        continue;
      }
      o.p_WO = p;
      placed = true;
    }
    if (!placed && on_course > 0) {
      return "cannot place obstacle " + std::to_string(k + 1) + " of " + std::to_string(b.count) +
             " (speed " + format_number(o.v_WO_W.norm()) + " m/s) after " +
             std::to_string(kPlacementAttempts) + " attempts: " + std::to_string(on_course) +
             " free positions were on a course that reaches a drone's start within " +
             format_number(kStartGraceTime) +
             " s (docs/world-format.md); lower the speeds or the count, or keep the block's "
             "region away from the starts";
    }
    if (!placed) {
      return "cannot place obstacle " + std::to_string(k + 1) + " of " + std::to_string(b.count) +
             " without overlaps after " + std::to_string(kPlacementAttempts) +
             " attempts; lower the count or the sizes, or enlarge the region";
    }
    occupied.add(o.p_WO, radius, -1);
    out.push_back(o);
  }
  return {};
}

}  // namespace cmasim::loader
