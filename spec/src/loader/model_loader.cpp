#include "loader/model_loader.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "cmasim/spec/embedded_files.hpp"
#include "loader/name_reader.hpp"
#include "loader/yaml_parse.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {
namespace {

constexpr std::string_view kModelKeys[] = {"name",      "mass", "inertia",   "arm_length", "rotors",
                                           "kf",        "km",   "max_rpm",   "motor_tau",  "drag",
                                           "collision", "mesh", "controller"};
constexpr std::string_view kRotorKeys[] = {"position", "spin"};
constexpr std::string_view kCollisionKeys[] = {"shape", "radius",      "height",
                                               "size",  "restitution", "friction"};
constexpr std::string_view kCollisionShapes[] = {"cylinder", "sphere", "box"};
constexpr std::string_view kMeshKeys[] = {"file", "scale"};
constexpr std::string_view kControllerKeys[] = {"kp_velocity_xy", "kp_velocity_z", "ki_velocity",
                                                "max_tilt_deg",   "max_accel",     "kp_attitude",
                                                "kp_rate",        "max_rate"};
constexpr int kMinRotors = 3;

void read_rotors(Reader& r, const YAML::Node& node, VehicleModel& m) {
  if (!node.IsSequence()) {
    r.error(node, "expected a sequence of rotors for 'rotors', got " + describe_node(node));
    return;
  }
  // Bounded before anything is allocated.
  if (node.size() < static_cast<std::size_t>(kMinRotors) ||
      node.size() > static_cast<std::size_t>(kMaxRotors)) {
    r.error(node, "a model needs " + std::to_string(kMinRotors) + " to " +
                      std::to_string(kMaxRotors) + " rotors, got " + std::to_string(node.size()));
    return;
  }
  m.rotors.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node rotor = node[i];
    if (!r.expect_map(rotor, "a rotor")) continue;
    r.check_keys(rotor, kRotorKeys, "a rotor");
    RotorSpec spec;
    if (r.require(rotor, "position", "a rotor")) {
      if (auto p = r.vec3(rotor["position"], "position")) spec.p_B = *p;
    }
    if (r.require(rotor, "spin", "a rotor")) {
      if (auto s = r.integer(rotor["spin"], "spin", -1, 1)) {
        if (*s == 0)
          r.error(rotor["spin"], "'spin' must be +1 (counter-clockwise seen from above) or -1");
        else
          spec.spin = static_cast<int>(*s);
      }
    }
    m.rotors.push_back(spec);
  }
}

void read_collision(Reader& r, const YAML::Node& node, VehicleModel& m) {
  if (!r.expect_map(node, "'collision'")) return;
  r.check_keys(node, kCollisionKeys, "'collision'");
  if (!r.require(node, "shape", "'collision'")) return;
  auto shape = r.string(node["shape"], "shape");
  if (!shape) return;
  if (*shape == "cylinder") {
    m.collision = CollisionKind::Cylinder;
    if (r.require(node, "radius", "a cylinder collision shape"))
      r.opt_number(node, "radius", m.collision_radius, positive("m"));
    if (r.require(node, "height", "a cylinder collision shape"))
      r.opt_number(node, "height", m.collision_height, positive("m"));
  } else if (*shape == "sphere") {
    m.collision = CollisionKind::Sphere;
    if (r.require(node, "radius", "a sphere collision shape"))
      r.opt_number(node, "radius", m.collision_radius, positive("m"));
  } else if (*shape == "box") {
    m.collision = CollisionKind::Box;
    if (r.require(node, "size", "a box collision shape"))
      r.opt_vec3(node, "size", m.collision_size, positive("m"));
  } else {
    std::string msg = "unknown collision shape '" + *shape + "'";
    if (auto c = closest_match(*shape, kCollisionShapes))
      msg += "; did you mean '" + std::string(*c) + "'?";
    r.error(node["shape"], msg + " (valid: " + join(kCollisionShapes) + ")");
  }
  // Contact properties of the drone's body (Bullet multiplies them with the other body's).
  r.opt_number(node, "restitution", m.restitution, in_range(0.0, 1.0));
  r.opt_number(node, "friction", m.friction, non_negative());
}

void read_controller(Reader& r, const YAML::Node& node, ControllerGains& g) {
  if (!r.expect_map(node, "'controller'")) return;
  r.check_keys(node, kControllerKeys, "'controller'");
  r.opt_number(node, "kp_velocity_xy", g.kp_velocity_xy, positive("1/s"));
  r.opt_number(node, "kp_velocity_z", g.kp_velocity_z, positive("1/s"));
  r.opt_number(node, "ki_velocity", g.ki_velocity, non_negative("1/s^2"));
  r.opt_number(node, "max_tilt_deg", g.max_tilt_deg, {0.0, 90.0, true, true, "deg"});
  r.opt_number(node, "max_accel", g.max_accel, positive("m/s^2"));
  r.opt_vec3(node, "kp_attitude", g.kp_attitude, positive("1/s"));
  r.opt_vec3(node, "kp_rate", g.kp_rate, positive("1/s"));
  r.opt_number(node, "max_rate", g.max_rate, positive("rad/s"));
}

}  // namespace

std::optional<VehicleModel> load_model_text(std::string_view text, const std::string& display_name,
                                            const std::string& base_dir,
                                            const std::string& default_name, MeshCache& meshes,
                                            Diagnostics& diag) {
  const int errors_before = diag.error_count();
  auto root = parse_yaml_map(text, display_name, "model file", diag);
  if (!root) return std::nullopt;
  Reader r(display_name, diag);
  const YAML::Node& n = *root;
  r.check_keys(n, kModelKeys, "a model");
  VehicleModel m;
  m.file = display_name;
  m.loc = r.loc(n);
  m.name = default_name;
  if (n["name"].IsDefined()) {
    if (auto s = read_name(r, n["name"], "a model's")) m.name = *s;
  } else {
    // The file's stem names the model: it reaches scene.json and the MCAP file like any name.
    check_name(r, m.loc, m.name, "a model without 'name:' is named by its file's stem; its");
  }
  for (const char* key :
       {"mass", "inertia", "arm_length", "rotors", "kf", "km", "max_rpm", "collision"})
    r.require(n, key, "a model");
  r.opt_number(n, "mass", m.mass, positive("kg"));
  r.opt_vec3(n, "inertia", m.inertia_B, positive("kg m^2"));
  r.opt_number(n, "arm_length", m.arm_length, positive("m"));
  if (n["rotors"].IsDefined()) read_rotors(r, n["rotors"], m);
  r.opt_number(n, "kf", m.kf, positive("N/rpm^2"));
  r.opt_number(n, "km", m.km, positive("N m/rpm^2"));
  r.opt_number(n, "max_rpm", m.max_rpm, positive("rpm"));
  r.opt_number(n, "motor_tau", m.motor_tau, positive("s"));
  r.opt_vec3(n, "drag", m.drag, non_negative("N s/m"));
  if (n["collision"].IsDefined()) read_collision(r, n["collision"], m);
  if (n["controller"].IsDefined()) read_controller(r, n["controller"], m.gains);

  // Principal moments of a rigid body obey the triangle inequality.
  const Vec3& I = m.inertia_B;
  if (I.minCoeff() > 0.0 &&
      (I.x() + I.y() < I.z() || I.y() + I.z() < I.x() || I.x() + I.z() < I.y()))
    r.error(n["inertia"], "'inertia' " + format_vec3(I) +
                              " is not physical: each principal moment must be at most the sum of "
                              "the other two");

  if (const YAML::Node mesh = n["mesh"]; mesh.IsDefined() && r.expect_map(mesh, "'mesh'")) {
    r.check_keys(mesh, kMeshKeys, "'mesh'");
    double scale = 1.0;
    r.opt_number(mesh, "scale", scale, positive());
    if (r.require(mesh, "file", "'mesh'")) {
      if (auto f = r.string(mesh["file"], "file")) {
        std::string err;
        m.mesh = meshes.get(resolve_path(base_dir, *f), scale, err);
        if (m.mesh < 0) r.error(mesh["file"], err);
      }
    }
  }
  if (diag.error_count() > errors_before) return std::nullopt;
  return m;
}

std::vector<std::string_view> builtin_model_names() {
  std::vector<std::string_view> names;
  for (const EmbeddedFile& f : embedded_files()) {
    std::string_view p = f.path;
    if (p.starts_with("models/") && p.ends_with(".yaml") &&
        p.find('/', 7) == std::string_view::npos)
      names.push_back(p.substr(7, p.size() - 7 - 5));
  }
  return names;
}

namespace {

// A shipped model parsed from its embedded text, once per process: the text never changes, and
// a sweep loads every cell's world (a model's YAML and its mesh were most of a cell's load).
// Only a model that parsed without a single diagnostic is kept, so nothing reported is lost.
struct ParsedBuiltin {
  VehicleModel model;
  const MeshData* mesh = nullptr;  // the model's mesh (model.mesh indexes `meshes` below)
  std::vector<MeshData> meshes;
};

std::optional<VehicleModel> builtin_model(const EmbeddedFile& file, const std::string& name,
                                          MeshCache& meshes, Diagnostics& diag) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const ParsedBuiltin>> parsed;
  const ParsedBuiltin* hit = nullptr;
  {
    std::lock_guard lock(mutex);
    if (auto it = parsed.find(name); it != parsed.end()) hit = it->second.get();
  }
  if (hit == nullptr) {
    auto entry = std::make_unique<ParsedBuiltin>();
    MeshCache own(entry->meshes);
    Diagnostics d;
    std::optional<VehicleModel> m =
        load_model_text(file.text, "<builtin>/" + name + ".yaml", "<builtin>/models", name, own, d);
    if (!m || !d.all().empty()) {
      // Not cached: parse it again into this world, where its diagnostics belong.
      return load_model_text(file.text, "<builtin>/" + name + ".yaml", "<builtin>/models", name,
                             meshes, diag);
    }
    entry->model = std::move(*m);
    if (entry->model.mesh >= 0)
      entry->mesh = &entry->meshes[static_cast<std::size_t>(entry->model.mesh)];
    std::lock_guard lock(mutex);
    hit = parsed.try_emplace(name, std::move(entry)).first->second.get();
  }
  VehicleModel m = hit->model;
  if (hit->mesh != nullptr) {
    m.mesh = meshes.add(*hit->mesh);
  }
  return m;
}

}  // namespace

int ModelRegistry::get(const std::string& name, const SourceLoc& at, Diagnostics& diag) {
  const bool is_path =
      name.find('/') != std::string::npos || name.ends_with(".yaml") || name.ends_with(".yml");
  const std::string key = is_path ? resolve_path(world_dir_, name) : name;
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  int& slot = index_[key];
  slot = -1;

  std::optional<VehicleModel> model;
  if (is_path) {
    std::string err;
    auto text = read_text_file(key, err);
    if (!text) {
      diag.error(at, "cannot load model '" + name + "': " + err);
      return -1;
    }
    const std::string dir = std::filesystem::path(key).parent_path().string();
    model = load_model_text(*text, key, dir, std::filesystem::path(key).stem().string(), *meshes_,
                            diag);
  } else {
    const std::string embedded = "models/" + name + ".yaml";
    const EmbeddedFile* found = nullptr;
    for (const EmbeddedFile& f : embedded_files())
      if (f.path == embedded) found = &f;
    if (found == nullptr) {
      const auto names = builtin_model_names();
      std::string msg = "unknown model '" + name + "'";
      if (auto c = closest_match(name, names)) msg += "; did you mean '" + std::string(*c) + "'?";
      diag.error(
          at, msg + " (shipped models: " + join(names) + "; or give a path to a model .yaml file)");
      return -1;
    }
    model = builtin_model(*found, name, *meshes_, diag);
  }
  if (!model) {
    diag.note(at, "in model '" + name + "' used here");
    return -1;
  }
  models_->push_back(std::move(*model));
  slot = static_cast<int>(models_->size()) - 1;
  return slot;
}

}  // namespace cmasim::loader
