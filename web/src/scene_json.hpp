#pragma once
// scene.json (written by `cmasim run`, export/src/scene_file.cpp) read and checked against the
// schema of what run writes: every key, its type and range, and the cross-references (a drone's
// community, an obstacle's mesh, a triangle's vertices). Anything else is a problem located
// "FILE:LINE:COL: error: ... (at drones[3].radius)", all of them at once (up to 20), so the page
// never gets a value it cannot draw. Parsed as a stream of SAX events into these structs: no
// JSON tree is built, and the number of values is bounded while reading.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "byte_reader.hpp"

namespace cmasim::web {

// The version of scene.json this reader knows (exports::kSceneFormatVersion; checked where
// both are visible, in replay_page.cpp).
inline constexpr int kSceneVersion = 1;

// Bounds on what scene.json may hold, beyond what the world loader allows (docs/replay.md).
inline constexpr double kMaxArenaSide = 1e6;        // m: the loader's bound on arena.size
inline constexpr double kMaxCoordinate = 1e7;       // m: any position (10 arenas of the largest)
inline constexpr std::size_t kMaxBodies = 100'000;  // drones; obstacles (the loader's bounds)
inline constexpr std::size_t kMaxText = 4096;       // bytes of a name or path

struct Where {
  long line = 0, column = 0;
};

struct SceneCommunity {
  std::string name, planner;
  std::array<double, 3> color{};
};
struct SceneDrone {
  long long community = -1;  // -1: not read (a problem)
  double radius = 0.0;
  Where community_at;
};
struct SceneObstacle {
  std::string shape;
  double radius = 0.0, height = 0.0;
  std::array<double, 3> size{};
  long long mesh = -1;
  bool is_static = false;
  std::uint64_t keys = 0;  // the keys given (bits in the order of the schema's fields)
  Where at, mesh_at;
};
struct SceneMesh {
  std::vector<float> vertices;           // x, y, z per vertex
  std::vector<std::uint32_t> triangles;  // 3 vertex indices per triangle
  std::uint32_t max_index = 0;
  Where at, max_index_at;
};

struct Scene {
  std::string world;
  std::uint64_t seed = 0;
  double duration = 0.0, record_rate = 0.0;
  std::array<double, 3> arena{};
  std::vector<SceneCommunity> communities;
  std::vector<SceneDrone> drones;
  std::vector<SceneObstacle> obstacles;
  std::vector<SceneMesh> meshes;
  // The numbers the page holds for the scene (its budget, ReplayOptions::max_samples).
  std::size_t page_numbers() const;
};

// Reads scene.json from `in` (named `path` in problems). At most `max_values` JSON values are
// read (a larger file is refused as soon as it passes them). Returns false with the problems
// appended if anything is wrong.
bool read_scene(ByteReader& in, const std::string& path, std::size_t max_values, Scene& scene,
                std::vector<std::string>& problems);

}  // namespace cmasim::web
