#include "loader/sensor_reader.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "loader/name_reader.hpp"

namespace cmasim::loader {
namespace {

constexpr std::string_view kSensorKeys[] = {
    "name",           "type",          "position",          "look_at",           "rate",
    "noise",          "shadows",       "edge_fattening_px", "lateral_jitter_px", "seed",
    "obstacle_slice", "vehicle_slice", "min_blob_px"};
constexpr std::string_view kSensorTypes[] = {"kinect_v1"};
constexpr std::string_view kNoiseModes[] = {"realistic", "ideal"};
constexpr std::string_view kInputKeys[] = {"obstacles", "sensor", "perceived_shape",
                                           "perceived_margin"};
constexpr std::string_view kInputKinds[] = {"truth", "perceived"};
constexpr std::string_view kShapes[] = {"cylinder", "sphere"};
constexpr double kRangeMin = 0.8, kRangeMax = 4.0;  // the Kinect V1's (perception/kinect.hpp)

// One of `choices`, or an error with a did-you-mean; returns the index or -1.
int read_choice(Reader& r, const YAML::Node& n, std::string_view what,
                std::span<const std::string_view> choices) {
  auto s = r.string(n, what);
  if (!s) return -1;
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == *s) return static_cast<int>(i);
  std::string msg = "unknown value '" + *s + "' for '" + std::string(what) + "'";
  if (auto c = closest_match(*s, choices)) msg += "; did you mean '" + std::string(*c) + "'?";
  r.error(n, msg + " (valid: " + join(choices) + ")");
  return -1;
}

void read_slice(Reader& r, const YAML::Node& n, std::string_view what, DepthSlice& out) {
  auto v = r.range(n, what, {kRangeMin, kRangeMax, false, false, "m"});
  if (!v) return;
  if ((*v)[0] >= (*v)[1]) {
    r.error(n, "'" + std::string(what) + "' must be [near, far] with near < far");
    return;
  }
  out = {(*v)[0], (*v)[1], true};
}

}  // namespace

void read_sensors(Reader& r, const YAML::Node& seq, WorldSpec& world) {
  if (!seq.IsSequence()) {
    r.error(seq, "expected a sequence of sensors for 'sensors', got " + describe_node(seq));
    return;
  }
  if (seq.size() > kMaxSensors) {
    r.error(seq, "too many sensors: " + std::to_string(seq.size()) + ", at most " +
                     std::to_string(kMaxSensors));
    return;
  }
  std::map<std::string, int> names;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const YAML::Node n = seq[i];
    if (!r.expect_map(n, "a sensor")) continue;
    r.check_keys(n, kSensorKeys, "a sensor");
    SensorSpec s;
    s.loc = r.loc(n);
    for (const char* key : {"name", "position", "look_at"}) r.require(n, key, "a sensor");
    if (const YAML::Node v = n["name"]; v.IsDefined()) {
      // The name also names the folder depth/<name>/.
      if (auto name = read_name(r, v, "a sensor's")) {
        s.name = *name;
        if (!names.emplace(*name, static_cast<int>(i)).second)
          r.error(v, "duplicate sensor name '" + *name + "'");
      }
    }
    if (const YAML::Node v = n["type"]; v.IsDefined()) read_choice(r, v, "type", kSensorTypes);
    r.opt_vec3(n, "position", s.position_W);
    r.opt_vec3(n, "look_at", s.look_at_W);
    if (const YAML::Node v = n["position"]; v.IsDefined()) {
      const Vec3& p = s.position_W;
      const Vec3& a = world.arena.size;
      if (!(p.x() > 0 && p.y() > 0 && p.z() > 0 && p.x() < a.x() && p.y() < a.y() && p.z() < a.z()))
        r.error(v, "a sensor must be inside the arena (0, 0, 0) .. " + format_vec3(a) + ", got " +
                       format_vec3(p));
    }
    if (const YAML::Node v = n["look_at"]; v.IsDefined()) {
      // A point to aim at, not a direction: within one arena's largest side of the arena. Far
      // beyond it the view direction (look_at - position) loses its precision, and at 1e308 it
      // overflows to NaN: the sensor saw nothing at all.
      const Vec3& p = s.look_at_W;
      const Vec3& a = world.arena.size;
      const double m = a.maxCoeff();
      if (!(p.x() >= -m && p.y() >= -m && p.z() >= -m && p.x() <= a.x() + m && p.y() <= a.y() + m &&
            p.z() <= a.z() + m))
        r.error(v, "a sensor's look_at must lie within the arena grown by its largest side, " +
                       format_vec3(Vec3(-m, -m, -m)) + " .. " + format_vec3(a + Vec3(m, m, m)) +
                       ", got " + format_vec3(p));
    }
    if (n["position"].IsDefined() && n["look_at"].IsDefined() &&
        (s.position_W - s.look_at_W).norm() < 1e-6)
      r.error(n["look_at"], "a sensor's look_at must differ from its position");
    r.opt_number(n, "rate", s.rate_hz, {0.0, 120.0, true, false, "Hz"});
    if (n["rate"].IsDefined() && s.rate_hz > world.physics.rate_hz)
      r.error(n["rate"], "the sensor rate " + format_number(s.rate_hz) +
                             " Hz exceeds the physics rate " +
                             format_number(world.physics.rate_hz) + " Hz");
    if (const YAML::Node v = n["noise"]; v.IsDefined()) {
      const int c = read_choice(r, v, "noise", kNoiseModes);
      if (c >= 0) s.noise = c == 0 ? SensorNoise::Realistic : SensorNoise::Ideal;
    }
    r.opt_bool(n, "shadows", s.shadows);
    r.opt_int(n, "edge_fattening_px", s.edge_fattening_px, 0, 2);
    r.opt_number(n, "lateral_jitter_px", s.lateral_jitter_px, in_range(0.0, 2.0, "px"));
    // Default seed: the world's, mixed with the sensor's position in the list.
    s.seed = world.seed * 0x9E3779B97F4A7C15ull + 0x51ED + i;
    if (const YAML::Node v = n["seed"]; v.IsDefined()) {
      if (auto x = r.unsigned64(v, "seed")) s.seed = *x;
    }
    if (const YAML::Node v = n["obstacle_slice"]; v.IsDefined())
      read_slice(r, v, "obstacle_slice", s.obstacle_slice);
    if (const YAML::Node v = n["vehicle_slice"]; v.IsDefined())
      read_slice(r, v, "vehicle_slice", s.vehicle_slice);
    r.opt_int(n, "min_blob_px", s.min_blob_px, 1, 100000);
    world.sensors.push_back(s);
  }
}

std::span<const std::string_view> obstacle_input_keys() {
  return kInputKeys;
}

bool is_obstacle_input_key(std::string_view key) {
  for (std::string_view k : kInputKeys)
    if (k == key) return true;
  return false;
}

ObstacleInput read_obstacle_input(Reader& r, const YAML::Node& block, const ObstacleInput& base,
                                  const WorldSpec& world) {
  ObstacleInput in = base;
  if (!block.IsMap()) return in;
  in.loc = r.loc(block);
  const YAML::Node kind = block["obstacles"];
  if (kind.IsDefined()) {
    const int c = read_choice(r, kind, "planner.obstacles", kInputKinds);
    if (c == 0) {
      in = ObstacleInput{};
      in.loc = r.loc(block);
    }
    if (c == 1) in.kind = ObstacleInputKind::Perceived;
  }
  if (const YAML::Node v = block["sensor"]; v.IsDefined()) {
    std::vector<YAML::Node> items;
    if (v.IsSequence()) {
      for (std::size_t i = 0; i < v.size(); ++i) items.push_back(v[i]);
      if (items.empty()) r.error(v, "'planner.sensor' must name at least one sensor");
    } else {
      items.push_back(v);
    }
    std::vector<std::string_view> names;
    for (const SensorSpec& s : world.sensors) names.push_back(s.name);
    in.sensors.clear();
    for (const YAML::Node& item : items) {
      auto name = r.string(item, "planner.sensor");
      if (!name) continue;
      int found = -1;
      for (std::size_t i = 0; i < world.sensors.size(); ++i)
        if (world.sensors[i].name == *name) found = static_cast<int>(i);
      if (found < 0) {
        std::string msg = "unknown sensor '" + *name + "'";
        if (auto c = closest_match(*name, names))
          msg += "; did you mean '" + std::string(*c) + "'?";
        r.error(item, names.empty() ? msg + " (the world has no 'sensors')"
                                    : msg + " (sensors: " + join(names) + ")");
      } else if (std::find(in.sensors.begin(), in.sensors.end(), found) != in.sensors.end()) {
        r.error(item, "sensor '" + *name + "' is named twice");
      } else {
        in.sensors.push_back(found);
      }
    }
  }
  if (const YAML::Node v = block["perceived_shape"]; v.IsDefined()) {
    const int c = read_choice(r, v, "planner.perceived_shape", kShapes);
    if (c >= 0) in.shape = c == 0 ? PerceivedShape::Cylinder : PerceivedShape::Sphere;
  }
  if (const YAML::Node v = block["perceived_margin"]; v.IsDefined()) {
    if (auto x = r.number(v, "planner.perceived_margin", in_range(0.0, 10.0, "m"))) in.margin = *x;
  }
  if (in.kind == ObstacleInputKind::Perceived && in.sensors.empty() && !block["sensor"].IsDefined())
    r.error(kind.IsDefined() ? kind : block,
            "'obstacles: perceived' needs 'sensor: NAME' (or a list of names) from 'sensors'");
  if (in.kind == ObstacleInputKind::Truth) {
    for (const char* key : {"sensor", "perceived_shape", "perceived_margin"})
      if (const YAML::Node v = block[key]; v.IsDefined())
        r.error(r.key_node(block, key),
                std::string("'") + key + "' applies only with 'obstacles: perceived'");
  }
  return in;
}

}  // namespace cmasim::loader
