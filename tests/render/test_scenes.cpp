#include "test_scenes.hpp"

#include <fstream>
#include <sstream>

namespace cmasim::render::test {

MeshData read_obj(const std::string& path, double scale) {
  MeshData m;
  m.path = path;
  m.scale = scale;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      double x = 0, y = 0, z = 0;
      ss >> x >> y >> z;
      m.vertices.emplace_back(scale * x, scale * y, scale * z);
    } else if (tag == "f") {
      std::array<std::uint32_t, 3> t{};
      for (auto& i : t) {
        ss >> i;
        --i;
      }
      m.triangles.push_back(t);
    }
  }
  if (!m.vertices.empty()) {
    m.aabb_min = m.aabb_max = m.vertices[0];
    for (const Vec3& v : m.vertices) {
      m.aabb_min = m.aabb_min.cwiseMin(v);
      m.aabb_max = m.aabb_max.cwiseMax(v);
    }
  }
  return m;
}

WorldSpec small_world() {
  WorldSpec w;
  w.name = "small";
  w.arena.size = Vec3(4.0, 3.0, 2.5);
  w.meshes.push_back(read_obj(CMASIM_SOURCE_DIR "/models/meshes/quadrotor.obj", 0.25));
  ObstacleSpec s;
  s.shape = ShapeKind::Sphere;
  s.radius = 0.4;
  s.p_WO = Vec3(1.0, 2.0, 0.8);
  w.obstacles.push_back(s);
  ObstacleSpec b;
  b.shape = ShapeKind::Box;
  b.size = Vec3(0.6, 0.4, 1.0);
  b.p_WO = Vec3(2.8, 1.0, 0.5);
  b.q_WO = Quat(Eigen::AngleAxisd(0.5, Vec3::UnitZ()));
  w.obstacles.push_back(b);
  ObstacleSpec c;
  c.shape = ShapeKind::Cylinder;
  c.radius = 0.25;
  c.height = 1.5;
  c.p_WO = Vec3(2.0, 2.2, 0.75);
  w.obstacles.push_back(c);
  VehicleModel quad;
  quad.name = "quad";
  quad.collision_radius = 0.25;
  quad.collision_height = 0.08;
  quad.mesh = 0;
  w.models.push_back(quad);
  VehicleModel disc = quad;
  disc.name = "disc";
  disc.mesh = -1;
  w.models.push_back(disc);
  const Vec3 starts[4] = {{0.5, 0.5, 1.0}, {0.5, 1.1, 1.0}, {3.5, 2.5, 1.5}, {3.0, 2.5, 1.5}};
  const Vec3 goals[4] = {{3.5, 2.5, 1.5}, {3.5, 2.0, 1.5}, {0.5, 0.5, 1.0}, {1.0, 0.5, 1.0}};
  for (int k = 0; k < 2; ++k) {
    CommunitySpec cs;
    cs.name = k == 0 ? "alpha" : "beta";
    cs.model = k;
    cs.count = 2;
    cs.start_W = starts[2 * k];
    cs.goal_W = goals[2 * k];
    cs.tolerance = 0.2;
    w.communities.push_back(cs);
  }
  for (int i = 0; i < 4; ++i) {
    DroneSpec d;
    d.community = i / 2;
    d.model = i / 2;
    d.start_W = starts[i];
    d.goal_W = goals[i];
    w.drones.push_back(d);
  }
  return w;
}

SimState initial_state(const WorldSpec& spec) {
  SimState s;
  for (const DroneSpec& d : spec.drones) {
    DroneState ds;
    ds.p_WB = d.start_W;
    s.drones.push_back(ds);
  }
  for (const ObstacleSpec& o : spec.obstacles) {
    ObstacleState os;
    os.p_WO = o.p_WO;
    os.q_WO = o.q_WO;
    s.obstacles.push_back(os);
  }
  return s;
}

WorldSpec sphere_world(const Vec3& p_W, double radius) {
  WorldSpec w;
  w.arena.size = Vec3(10.0, 10.0, 10.0);
  ObstacleSpec s;
  s.shape = ShapeKind::Sphere;
  s.radius = radius;
  s.p_WO = p_W;
  w.obstacles.push_back(s);
  return w;
}

}  // namespace cmasim::render::test
