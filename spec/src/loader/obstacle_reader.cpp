#include "loader/obstacle_reader.hpp"

#include <cmath>
#include <numbers>

namespace cmasim::loader {
namespace {

constexpr std::string_view kObstacleKeys[] = {
    "shape",       "radius",          "size",     "height",           "file", "scale",
    "position",    "orientation_deg", "velocity", "angular_velocity", "mass", "gravity",
    "restitution", "friction",        "random"};
constexpr std::string_view kRandomKeys[] = {"count",  "shape",       "radius",   "size",
                                            "height", "speed",       "mass",     "gravity",
                                            "region", "restitution", "friction", "seed"};
constexpr std::string_view kShapes[] = {"sphere", "box", "cylinder", "mesh"};
constexpr std::string_view kRandomShapes[] = {"sphere", "box", "cylinder"};

std::optional<ShapeKind> read_shape(Reader& r, const YAML::Node& node,
                                    std::span<const std::string_view> valid) {
  auto s = r.string(node, "shape");
  if (!s) return std::nullopt;
  for (std::size_t i = 0; i < valid.size(); ++i)
    if (valid[i] == *s) return static_cast<ShapeKind>(i);  // kShapes order matches ShapeKind
  std::string msg = "unknown shape '" + *s + "'";
  if (auto c = closest_match(*s, valid)) msg += "; did you mean '" + std::string(*c) + "'?";
  r.error(node, msg + " (valid: " + join(valid) + ")");
  return std::nullopt;
}

// Keys that only make sense for some shapes; giving them elsewhere is most likely a mistake.
void check_shape_keys(Reader& r, const YAML::Node& map, ShapeKind shape, std::string_view what) {
  struct Rule {
    std::string_view key;
    bool sphere, box, cylinder, mesh;
  };
  static constexpr Rule kRules[] = {{"radius", true, false, true, false},
                                    {"size", false, true, false, false},
                                    {"height", false, false, true, false},
                                    {"file", false, false, false, true},
                                    {"scale", false, false, false, true}};
  const std::string_view shape_name = kShapes[static_cast<int>(shape)];
  for (const Rule& rule : kRules) {
    const bool ok = shape == ShapeKind::Sphere     ? rule.sphere
                    : shape == ShapeKind::Box      ? rule.box
                    : shape == ShapeKind::Cylinder ? rule.cylinder
                                                   : rule.mesh;
    if (!ok && map[std::string(rule.key)].IsDefined())
      r.error(r.key_node(map, rule.key), "key '" + std::string(rule.key) +
                                             "' does not apply to a " + std::string(shape_name) +
                                             " " + std::string(what));
  }
}

Quat quat_from_rpy_deg(const Vec3& rpy_deg) {
  const Vec3 a = rpy_deg * (std::numbers::pi / 180.0);
  // Intrinsic z-y'-x'' (yaw, then pitch, then roll): R = Rz(yaw) Ry(pitch) Rx(roll).
  return Quat(Eigen::AngleAxisd(a.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(a.y(), Vec3::UnitY()) *
              Eigen::AngleAxisd(a.x(), Vec3::UnitX()))
      .normalized();
}

std::optional<RandomBlock> read_random(Reader& r, const YAML::Node& node) {
  if (!r.expect_map(node, "'random'")) return std::nullopt;
  const int errors_before = r.diag().error_count();
  r.check_keys(node, kRandomKeys, "a random block");
  RandomBlock b;
  b.loc = r.loc(node);
  if (r.require(node, "count", "a random block")) {
    if (auto c = r.integer(node["count"], "count", 0, kMaxObstacles))
      b.count = static_cast<int>(*c);
  }
  if (const YAML::Node s = node["shape"]; s.IsDefined()) {
    if (auto shape = read_shape(r, s, kRandomShapes)) b.shape = *shape;
  }
  check_shape_keys(r, node, b.shape, "random block");
  auto opt_range = [&](const char* key, Range& out, const Bound& bound) {
    if (const YAML::Node n = node[key]; n.IsDefined())
      if (auto v = r.range(n, key, bound)) out = *v;
  };
  opt_range("radius", b.radius, positive("m"));
  opt_range("size", b.size, positive("m"));
  opt_range("height", b.height, positive("m"));
  opt_range("speed", b.speed, non_negative("m/s"));
  opt_range("mass", b.mass, non_negative("kg"));
  r.opt_bool(node, "gravity", b.gravity);
  r.opt_number(node, "restitution", b.restitution, in_range(0.0, 1.0));
  r.opt_number(node, "friction", b.friction, non_negative());
  if (const YAML::Node s = node["seed"]; s.IsDefined()) {
    if (auto v = r.unsigned64(s, "seed")) b.seed_offset = *v;
  }
  if (const YAML::Node reg = node["region"]; reg.IsDefined()) {
    if (!reg.IsSequence() || reg.size() != 2) {
      r.error(reg, "expected 'region' as [[xmin, ymin, zmin], [xmax, ymax, zmax]], got " +
                       describe_node(reg));
    } else {
      auto lo = r.vec3(reg[0], "region");
      auto hi = r.vec3(reg[1], "region");
      if (lo && hi) {
        if ((lo->array() >= hi->array()).any())
          r.error(reg, "'region' must have min < max on every axis, got " + format_vec3(*lo) +
                           " to " + format_vec3(*hi));
        b.has_region = true;
        b.region_min = *lo;
        b.region_max = *hi;
      }
    }
  }
  if (b.mass[0] == 0.0 && b.mass[1] > 0.0)
    r.error(node["mass"],
            "a random block's mass is either 0 (static obstacles) or a range of "
            "positive masses, not a range that includes 0");
  else if (b.mass[1] == 0.0 && b.speed[1] > 0.0)
    r.error(node["speed"], "static random obstacles (mass 0) cannot have a speed");
  if (r.diag().error_count() > errors_before) return std::nullopt;
  return b;
}

}  // namespace

double obstacle_bounding_radius(const ObstacleSpec& o, const std::vector<MeshData>& meshes) {
  switch (o.shape) {
    case ShapeKind::Sphere:
      return o.radius;
    case ShapeKind::Box:
      return 0.5 * o.size.norm();
    case ShapeKind::Cylinder:
      return std::sqrt(o.radius * o.radius + 0.25 * o.height * o.height);
    case ShapeKind::Mesh: {
      if (o.mesh < 0 || o.mesh >= static_cast<int>(meshes.size())) return 0.0;
      double r2 = 0.0;
      for (const Vec3& v : meshes[o.mesh].vertices) r2 = std::max(r2, v.squaredNorm());
      return std::sqrt(r2);
    }
  }
  return 0.0;
}

std::optional<ObstacleEntry> read_obstacle_entry(Reader& r, const YAML::Node& node,
                                                 const std::string& base_dir, MeshCache& meshes) {
  if (!r.expect_map(node, "an obstacle")) return std::nullopt;
  if (const YAML::Node rnd = node["random"]; rnd.IsDefined()) {
    if (node.size() != 1) {
      r.error(node, "a random block must be the only key of its entry: {random: {...}}");
      return std::nullopt;
    }
    auto block = read_random(r, rnd);
    if (!block) return std::nullopt;
    return ObstacleEntry{std::nullopt, std::move(block)};
  }

  const int errors_before = r.diag().error_count();
  r.check_keys(node, std::span(kObstacleKeys).first(std::size(kObstacleKeys) - 1), "an obstacle");
  ObstacleSpec o;
  o.loc = r.loc(node);
  bool have_shape = false;
  if (r.require(node, "shape", "an obstacle")) {
    if (auto s = read_shape(r, node["shape"], kShapes)) o.shape = *s, have_shape = true;
  }
  if (have_shape) {
    check_shape_keys(r, node, o.shape, "obstacle");
    switch (o.shape) {
      case ShapeKind::Sphere:
        if (r.require(node, "radius", "a sphere obstacle"))
          r.opt_number(node, "radius", o.radius, positive("m"));
        break;
      case ShapeKind::Box:
        if (r.require(node, "size", "a box obstacle"))
          r.opt_vec3(node, "size", o.size, positive("m"));
        break;
      case ShapeKind::Cylinder:
        if (r.require(node, "radius", "a cylinder obstacle"))
          r.opt_number(node, "radius", o.radius, positive("m"));
        if (r.require(node, "height", "a cylinder obstacle"))
          r.opt_number(node, "height", o.height, positive("m"));
        break;
      case ShapeKind::Mesh: {
        double scale = 1.0;
        r.opt_number(node, "scale", scale, positive());
        if (r.require(node, "file", "a mesh obstacle")) {
          if (auto f = r.string(node["file"], "file")) {
            std::string err;
            o.mesh = meshes.get(resolve_path(base_dir, *f), scale, err);
            if (o.mesh < 0) r.error(node["file"], err);
          }
        }
        break;
      }
    }
  }
  if (r.require(node, "position", "an obstacle")) r.opt_vec3(node, "position", o.p_WO);
  if (const YAML::Node n = node["orientation_deg"]; n.IsDefined()) {
    if (auto rpy = r.vec3(n, "orientation_deg")) o.q_WO = quat_from_rpy_deg(*rpy);
  }
  r.opt_vec3(node, "velocity", o.v_WO_W);
  r.opt_vec3(node, "angular_velocity", o.w_WO_W);
  r.opt_number(node, "mass", o.mass, non_negative("kg"));
  r.opt_bool(node, "gravity", o.gravity);
  r.opt_number(node, "restitution", o.restitution, in_range(0.0, 1.0));
  r.opt_number(node, "friction", o.friction, non_negative());
  if (o.mass == 0.0 && (!o.v_WO_W.isZero() || !o.w_WO_W.isZero()))
    r.error(node, "a static obstacle (mass 0) cannot have a velocity");
  if (r.diag().error_count() > errors_before) return std::nullopt;
  return ObstacleEntry{std::move(o), std::nullopt};
}

}  // namespace cmasim::loader
