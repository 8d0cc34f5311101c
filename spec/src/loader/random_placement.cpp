#include "loader/random_placement.hpp"

#include <cmath>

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

Vec3 half_extents(const ObstacleSpec& o) {
  switch (o.shape) {
    case ShapeKind::Sphere:
      return Vec3::Constant(o.radius);
    case ShapeKind::Box:
      return 0.5 * o.size;
    case ShapeKind::Cylinder:
      return Vec3(o.radius, o.radius, 0.5 * o.height);
    case ShapeKind::Mesh:
      break;
  }
  return Vec3::Zero();
}

}  // namespace

double max_bounding_radius(const RandomBlock& b) {
  switch (b.shape) {
    case ShapeKind::Sphere:
      return b.radius[1];
    case ShapeKind::Box:
      return 0.5 * std::sqrt(3.0) * b.size[1];
    case ShapeKind::Cylinder:
      return std::sqrt(b.radius[1] * b.radius[1] + 0.25 * b.height[1] * b.height[1]);
    case ShapeKind::Mesh:
      break;
  }
  return 0.0;
}

std::string place_random_block(const RandomBlock& b, int block_ordinal, std::uint64_t world_seed,
                               const ArenaSpec& arena, SphereGrid& occupied,
                               std::vector<ObstacleSpec>& out) {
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
    const Vec3 h = half_extents(o);
    const double radius = obstacle_bounding_radius(o, {});
    const Vec3 pmin = lo + h, pmax = hi - h;
    if ((pmin.array() > pmax.array()).any()) {
      return "obstacle " + std::to_string(k + 1) + " of " + std::to_string(b.count) +
             " (half extents " + format_vec3(h) + " m) does not fit in the region " +
             format_vec3(lo) + " to " + format_vec3(hi);
    }
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      if (occupied.work() > kMaxPlacementWork) {
        return "placing obstacle " + std::to_string(k + 1) + " of " + std::to_string(b.count) +
               " needs more than " + std::to_string(kMaxPlacementWork) +
               " overlap tests (the region is too crowded); lower the count or the sizes, or "
               "enlarge the region";
      }
      const Vec3 p(rng.uniform(pmin.x(), pmax.x()), rng.uniform(pmin.y(), pmax.y()),
                   rng.uniform(pmin.z(), pmax.z()));
      if (occupied.find_overlap(p, radius) >= 0) continue;
      o.p_WO = p;
      placed = true;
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
