#pragma once
// `obstacles:` entries: explicit obstacles, and `random:` blocks (expanded later, once every
// fixed obstacle and drone start is known).
#include "loader/yaml.hpp"

#include <array>
#include <cstdint>
#include <optional>

#include "cmasim/spec/world_spec.hpp"
#include "loader/mesh_loader.hpp"
#include "loader/yaml_reader.hpp"

namespace cmasim::loader {

using Range = std::array<double, 2>;

struct RandomBlock {
  int count = 0;
  ShapeKind shape = ShapeKind::Sphere;
  Range radius{0.25, 0.5};  // sphere, cylinder [m]
  Range size{0.5, 1.0};     // box: each side drawn independently [m]
  Range height{0.5, 1.5};   // cylinder [m]
  Range speed{0.0, 0.0};    // [m/s], in a uniformly random direction
  Range mass{1.0, 1.0};     // [kg]
  bool gravity = false;
  double restitution = 1.0;
  double friction = 0.0;
  bool has_region = false;
  Vec3 region_min = Vec3::Zero(), region_max = Vec3::Zero();
  std::uint64_t seed_offset = 0;
  SourceLoc loc;
};

// One entry of `obstacles:`, in file order.
struct ObstacleEntry {
  std::optional<ObstacleSpec> fixed;
  std::optional<RandomBlock> random;
};

// Reads one list element; nullopt if it is in error (reported).
std::optional<ObstacleEntry> read_obstacle_entry(Reader& r, const YAML::Node& node,
                                                 const std::string& base_dir, MeshCache& meshes);

// Radius of a sphere about p_WO containing the obstacle [m].
double obstacle_bounding_radius(const ObstacleSpec& o, const std::vector<MeshData>& meshes);

}  // namespace cmasim::loader
