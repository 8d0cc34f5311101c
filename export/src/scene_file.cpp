#include "cmasim/export/scene_file.hpp"

#include <nlohmann/json.hpp>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/render/renderer.hpp"

namespace cmasim::exports {
namespace {

nlohmann::json vec(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

void write_scene_file(const OutputDir& out, const WorldSpec& spec) {
  using nlohmann::json;
  json j;
  j["format"] = "cmasim-scene";
  j["version"] = kSceneFormatVersion;
  j["world"] = spec.name;
  j["world_file"] = spec.file;
  j["seed"] = spec.seed;
  j["duration"] = spec.duration;
  j["record_rate"] = spec.record.rate_hz;
  j["arena"] = {{"size", vec(spec.arena.size)}};
  json communities = json::array();
  for (std::size_t c = 0; c < spec.communities.size(); ++c) {
    const Eigen::Vector3f col = render::community_color(static_cast<int>(c));
    communities.push_back({{"name", spec.communities[c].name},
                           {"color", {col.x(), col.y(), col.z()}},
                           {"planner", std::string(planner_name(spec.communities[c]))}});
  }
  j["communities"] = communities;
  json drones = json::array();
  for (const DroneSpec& d : spec.drones) {
    const VehicleModel& m = spec.models[static_cast<std::size_t>(d.model)];
    drones.push_back({{"community", d.community},
                      {"model", m.name},
                      {"radius", m.bounding_radius()},
                      {"start", vec(d.start_W)},
                      {"goal", vec(d.goal_W)}});
  }
  j["drones"] = drones;
  json obstacles = json::array();
  for (const ObstacleSpec& o : spec.obstacles) {
    json e = {{"shape", std::string(shape_name(o.shape))}};
    switch (o.shape) {
      case ShapeKind::Sphere:
        e["radius"] = o.radius;
        break;
      case ShapeKind::Cylinder:
        e["radius"] = o.radius;
        e["height"] = o.height;
        break;
      case ShapeKind::Box:
        e["size"] = vec(o.size);
        break;
      case ShapeKind::Mesh:
        e["mesh"] = o.mesh;
        break;
    }
    e["static"] = o.mass == 0.0;
    obstacles.push_back(e);
  }
  j["obstacles"] = obstacles;
  json meshes = json::array();
  for (const MeshData& m : spec.meshes) {
    json v = json::array(), t = json::array();
    for (const Vec3& p : m.vertices) {
      v.push_back(p.x());
      v.push_back(p.y());
      v.push_back(p.z());
    }
    for (const auto& tri : m.triangles)
      for (std::uint32_t k : tri) t.push_back(k);
    meshes.push_back({{"vertices", v}, {"triangles", t}});
  }
  j["meshes"] = meshes;
  out.write_atomically("scene.json", j.dump() + "\n");
}

}  // namespace cmasim::exports
