// Renderer: uploads the static scene once, then draws each frame with a few instanced calls.
#include "cmasim/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

#include "cmasim/render/gl_context.hpp"
#include "cmasim/render/render_error.hpp"
#include "geometry.hpp"
#include "gl_program.hpp"
#include "shaders.hpp"

namespace cmasim::render {
namespace {

constexpr int kInstanceFloats = 20;  // 4x4 model matrix (column-major) + RGBA
constexpr int kFlatFloats = 7;       // x y z r g b a
constexpr std::size_t kMaxTrailPointsTotal = 2'000'000;

enum BuiltinMesh : int { kSphere = 0, kCube = 1, kCylinder = 2, kBuiltinCount = 3 };

struct MeshGpu {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
  bool cull = false;  // built-in shapes are closed and wound outward
};

struct Group {
  int mesh = 0;
  int first = 0;  // first instance slot
  int count = 0;
};

struct Range {
  GLint first = 0;
  GLsizei count = 0;
};

using Rgba = std::array<float, 4>;

Rgba obstacle_color(const ObstacleSpec& o) {
  switch (o.shape) {
    case ShapeKind::Sphere:
      return {0.60f, 0.63f, 0.68f, 1.0f};
    case ShapeKind::Box:
      return {0.74f, 0.60f, 0.42f, 1.0f};
    case ShapeKind::Cylinder:
      return {0.52f, 0.66f, 0.60f, 1.0f};
    case ShapeKind::Mesh:
      break;
  }
  return {0.70f, 0.58f, 0.50f, 1.0f};
}

void push_flat(std::vector<float>& v, const Vec3& p, const Rgba& c) {
  v.insert(v.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()),
                     static_cast<float>(p.z()), c[0], c[1], c[2], c[3]});
}

// A quad as two triangles, wound counter-clockwise seen from the side `facing` points to.
void push_quad(std::vector<float>& v, std::array<Vec3, 4> q, const Vec3& facing, const Rgba& c) {
  if ((q[1] - q[0]).cross(q[2] - q[0]).dot(facing) < 0) std::swap(q[1], q[3]);
  for (int i : {0, 1, 2, 0, 2, 3}) push_flat(v, q[i], c);
}

int trail_capacity(int drones, int wanted) {
  if (drones <= 0) return std::max(2, wanted);
  const auto cap = static_cast<int>(kMaxTrailPointsTotal / static_cast<std::size_t>(drones));
  return std::max(2, std::min(wanted, cap));
}

}  // namespace

Eigen::Vector3f community_color(int c) {
  static constexpr std::array<std::array<float, 3>, 8> kPalette = {{
      {0.12f, 0.47f, 0.71f},  // blue
      {0.84f, 0.15f, 0.16f},  // red
      {0.17f, 0.63f, 0.17f},  // green
      {1.00f, 0.50f, 0.05f},  // orange
      {0.58f, 0.40f, 0.74f},  // purple
      {0.09f, 0.75f, 0.81f},  // cyan
      {0.89f, 0.47f, 0.76f},  // pink
      {0.55f, 0.34f, 0.29f},  // brown
  }};
  const auto& p = kPalette[static_cast<std::size_t>(((c % 8) + 8) % 8)];
  return {p[0], p[1], p[2]};
}

struct Renderer::Impl {
  const WorldSpec& spec;
  RenderOptions options;
  GlContext ctx;
  GLuint mesh_prog = 0, flat_prog = 0;
  GLint u_mesh_view_proj = -1, u_light = -1, u_fill = -1, u_flat_view_proj = -1;
  std::vector<MeshGpu> meshes;  // built-ins, then spec.meshes
  GLuint instance_vbo = 0;
  std::vector<float> instances;  // slots grouped by mesh
  std::vector<Group> groups;
  std::vector<int> obstacle_slot, drone_slot;
  std::vector<Eigen::Matrix4f> obstacle_scale, drone_scale;  // shape scale, applied after pose
  std::vector<Rgba> obstacle_rgba, drone_rgba;
  std::vector<double> drone_radius;  // [m], for min_drone_px
  GLuint static_vao = 0, static_vbo = 0;
  Range room_faces, grid_lines, goal_lines;
  GLuint trail_vao = 0, trail_vbo = 0;
  std::vector<float> trail_vertices;
  GLsizei trail_vertex_count = 0;
  std::vector<float> depth_raw;
  Camera last_cam;
  int last_w = 0, last_h = 0;

  Impl(const WorldSpec& s, const RenderOptions& o) : spec(s), options(o) {}

  MeshGpu upload(const GpuMesh& m, bool cull) {
    MeshGpu g;
    g.cull = cull;
    g.index_count = static_cast<GLsizei>(m.indices.size());
    gl_api().glGenVertexArrays(1, &g.vao);
    gl_api().glBindVertexArray(g.vao);
    gl_api().glGenBuffers(1, &g.vbo);
    gl_api().glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    gl_api().glBufferData(GL_ARRAY_BUFFER,
                          static_cast<GLsizeiptr>(m.vertices.size() * sizeof(float)),
                          m.vertices.data(), GL_STATIC_DRAW);
    gl_api().glEnableVertexAttribArray(0);
    gl_api().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    gl_api().glEnableVertexAttribArray(1);
    gl_api().glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                                   reinterpret_cast<const void*>(3 * sizeof(float)));
    gl_api().glGenBuffers(1, &g.ebo);
    gl_api().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    gl_api().glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                          static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                          m.indices.data(), GL_STATIC_DRAW);
    gl_api().glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    for (int k = 0; k < 5; ++k) {
      gl_api().glEnableVertexAttribArray(2 + k);
      gl_api().glVertexAttribDivisor(2 + k, 1);
    }
    gl_api().glBindVertexArray(0);
    return g;
  }

  static GLuint make_flat_vao(GLuint vbo) {
    GLuint vao = 0;
    gl_api().glGenVertexArrays(1, &vao);
    gl_api().glBindVertexArray(vao);
    gl_api().glBindBuffer(GL_ARRAY_BUFFER, vbo);
    gl_api().glEnableVertexAttribArray(0);
    gl_api().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kFlatFloats * sizeof(float), nullptr);
    gl_api().glEnableVertexAttribArray(1);
    gl_api().glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, kFlatFloats * sizeof(float),
                                   reinterpret_cast<const void*>(3 * sizeof(float)));
    gl_api().glBindVertexArray(0);
    return vao;
  }

  bool mesh_ok(int m) const { return m >= 0 && m < static_cast<int>(spec.meshes.size()); }

  // Chooses each obstacle's and drone's mesh and scale, and gives it a fixed instance slot.
  void assign_instances() {
    const std::size_t no = spec.obstacles.size(), nd = spec.drones.size();
    std::vector<int> obstacle_mesh(no), drone_mesh(nd);
    obstacle_scale.resize(no);
    drone_scale.resize(nd);
    obstacle_rgba.resize(no);
    drone_rgba.resize(nd);
    drone_radius.resize(nd);
    auto scale = [](const Vec3& s) {
      Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
      for (int k = 0; k < 3; ++k) m(k, k) = static_cast<float>(std::max(s[k], 1e-6));
      return m;
    };
    for (std::size_t i = 0; i < no; ++i) {
      const ObstacleSpec& o = spec.obstacles[i];
      obstacle_rgba[i] = obstacle_color(o);
      switch (o.shape) {
        case ShapeKind::Sphere:
          obstacle_mesh[i] = kSphere;
          obstacle_scale[i] = scale(Vec3::Constant(o.radius));
          break;
        case ShapeKind::Box:
          obstacle_mesh[i] = kCube;
          obstacle_scale[i] = scale(o.size);
          break;
        case ShapeKind::Cylinder:
          obstacle_mesh[i] = kCylinder;
          obstacle_scale[i] = scale(Vec3(o.radius, o.radius, o.height));
          break;
        case ShapeKind::Mesh:
          if (mesh_ok(o.mesh)) {
            obstacle_mesh[i] = kBuiltinCount + o.mesh;
            obstacle_scale[i] = Eigen::Matrix4f::Identity();  // vertices are in metres
          } else {
            obstacle_mesh[i] = kCube;
            obstacle_scale[i] = scale(o.size);
          }
          break;
      }
    }
    for (std::size_t i = 0; i < nd; ++i) {
      const DroneSpec& d = spec.drones[i];
      const Eigen::Vector3f c = community_color(d.community);
      drone_rgba[i] = {c.x(), c.y(), c.z(), 1.0f};
      const bool model_ok = d.model >= 0 && d.model < static_cast<int>(spec.models.size());
      const VehicleModel* vm = model_ok ? &spec.models[static_cast<std::size_t>(d.model)] : nullptr;
      drone_radius[i] = vm != nullptr && vm->collision_radius > 0 ? vm->collision_radius : 0.1;
      if (vm != nullptr && mesh_ok(vm->mesh)) {
        drone_mesh[i] = kBuiltinCount + vm->mesh;
        drone_scale[i] = Eigen::Matrix4f::Identity();
      } else {
        // A flat disc of the collision radius.
        const double r = vm != nullptr && vm->collision_radius > 0 ? vm->collision_radius : 0.1;
        const double h = vm != nullptr && vm->collision_height > 0 ? vm->collision_height : 0.3 * r;
        drone_mesh[i] = kCylinder;
        drone_scale[i] = scale(Vec3(r, r, h));
      }
    }
    // Slots grouped by mesh, in mesh order, items in spec order within a group.
    const int nmesh = static_cast<int>(meshes.size());
    std::vector<int> counts(static_cast<std::size_t>(nmesh), 0);
    for (int m : obstacle_mesh) ++counts[static_cast<std::size_t>(m)];
    if (options.drones) {
      for (int m : drone_mesh) ++counts[static_cast<std::size_t>(m)];
    }
    std::vector<int> next(static_cast<std::size_t>(nmesh), 0);
    int total = 0;
    for (int m = 0; m < nmesh; ++m) {
      next[static_cast<std::size_t>(m)] = total;
      if (counts[static_cast<std::size_t>(m)] > 0) {
        groups.push_back({m, total, counts[static_cast<std::size_t>(m)]});
      }
      total += counts[static_cast<std::size_t>(m)];
    }
    obstacle_slot.resize(no);
    for (std::size_t i = 0; i < no; ++i) {
      obstacle_slot[i] = next[static_cast<std::size_t>(obstacle_mesh[i])]++;
    }
    drone_slot.assign(nd, -1);
    if (options.drones) {
      for (std::size_t i = 0; i < nd; ++i) {
        drone_slot[i] = next[static_cast<std::size_t>(drone_mesh[i])]++;
      }
    }
    instances.assign(static_cast<std::size_t>(total) * kInstanceFloats, 0.0f);
    gl_api().glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    gl_api().glBufferData(
        GL_ARRAY_BUFFER,
        static_cast<GLsizeiptr>(std::max<std::size_t>(instances.size(), 1) * sizeof(float)),
        nullptr, GL_DYNAMIC_DRAW);
  }

  void build_static_scene() {
    std::vector<float> v;
    const Vec3 s = spec.arena.size;
    // Room faces, visible from inside only (front faces point into the room).
    const Rgba floor_rgba{0.86f, 0.86f, 0.84f, 1.0f}, wall_rgba{0.94f, 0.95f, 0.97f, 1.0f};
    auto corner = [&s](int x, int y, int z) { return Vec3(x * s.x(), y * s.y(), z * s.z()); };
    if (options.arena) {
      push_quad(v, {corner(0, 0, 0), corner(1, 0, 0), corner(1, 1, 0), corner(0, 1, 0)},
                Vec3::UnitZ(), floor_rgba);
      push_quad(v, {corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)},
                -Vec3::UnitZ(), wall_rgba);
      push_quad(v, {corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1)},
                Vec3::UnitY(), wall_rgba);
      push_quad(v, {corner(0, 1, 0), corner(1, 1, 0), corner(1, 1, 1), corner(0, 1, 1)},
                -Vec3::UnitY(), wall_rgba);
      push_quad(v, {corner(0, 0, 0), corner(0, 1, 0), corner(0, 1, 1), corner(0, 0, 1)},
                Vec3::UnitX(), wall_rgba);
      push_quad(v, {corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1)},
                -Vec3::UnitX(), wall_rgba);
    }
    room_faces = {0, static_cast<GLsizei>(v.size() / kFlatFloats)};
    // Floor grid every metre (every 10 m in big arenas), darker every 5th line; arena edges.
    const int first_line = static_cast<int>(v.size() / kFlatFloats);
    if (options.arena) {
      // 1 m, or the power of ten that keeps it to at most ~200 lines a side in huge arenas.
      const double extent = std::max({s.x(), s.y(), 1.0});
      const double pitch =
          extent > 200.0 ? std::pow(10.0, std::ceil(std::log10(extent / 200.0))) : 1.0;
      const Rgba minor{0.74f, 0.74f, 0.74f, 1.0f}, major{0.62f, 0.62f, 0.64f, 1.0f};
      for (int i = 0; i * pitch <= s.x() + 1e-9; ++i) {
        const Rgba& col = i % 5 == 0 ? major : minor;
        push_flat(v, Vec3(i * pitch, 0, 0), col);
        push_flat(v, Vec3(i * pitch, s.y(), 0), col);
      }
      for (int j = 0; j * pitch <= s.y() + 1e-9; ++j) {
        const Rgba& col = j % 5 == 0 ? major : minor;
        push_flat(v, Vec3(0, j * pitch, 0), col);
        push_flat(v, Vec3(s.x(), j * pitch, 0), col);
      }
      const Rgba edge{0.42f, 0.43f, 0.48f, 1.0f};
      for (int a = 0; a < 3; ++a) {
        for (int k = 0; k < 4; ++k) {
          Vec3 p0 = Vec3::Zero();
          p0[(a + 1) % 3] = (k & 1) ? s[(a + 1) % 3] : 0.0;
          p0[(a + 2) % 3] = (k & 2) ? s[(a + 2) % 3] : 0.0;
          Vec3 p1 = p0;
          p1[a] = s[a];
          push_flat(v, p0, edge);
          push_flat(v, p1, edge);
        }
      }
    }
    grid_lines = {first_line, static_cast<GLsizei>(v.size() / kFlatFloats) - first_line};
    // Goal markers: a cross and a circle of the goal tolerance, in the community's colour.
    const int first_goal = static_cast<int>(v.size() / kFlatFloats);
    if (options.goals) {
      for (const DroneSpec& d : spec.drones) {
        const Eigen::Vector3f cc = 0.7f * community_color(d.community);
        const Rgba col{cc.x(), cc.y(), cc.z(), 1.0f};
        double tol = 0.25;
        if (d.community >= 0 && d.community < static_cast<int>(spec.communities.size())) {
          tol = spec.communities[static_cast<std::size_t>(d.community)].tolerance;
        }
        tol = std::max(tol, 0.05);
        for (int a = 0; a < 3; ++a) {
          push_flat(v, d.goal_W - tol * Vec3::Unit(a), col);
          push_flat(v, d.goal_W + tol * Vec3::Unit(a), col);
        }
        constexpr int kSegments = 16;
        for (int k = 0; k < kSegments; ++k) {
          const double a0 = 2.0 * std::numbers::pi * k / kSegments;
          const double a1 = 2.0 * std::numbers::pi * (k + 1) / kSegments;
          push_flat(v, d.goal_W + tol * Vec3(std::cos(a0), std::sin(a0), 0), col);
          push_flat(v, d.goal_W + tol * Vec3(std::cos(a1), std::sin(a1), 0), col);
        }
      }
    }
    goal_lines = {first_goal, static_cast<GLsizei>(v.size() / kFlatFloats) - first_goal};
    gl_api().glGenBuffers(1, &static_vbo);
    gl_api().glBindBuffer(GL_ARRAY_BUFFER, static_vbo);
    gl_api().glBufferData(
        GL_ARRAY_BUFFER,
        static_cast<GLsizeiptr>(std::max<std::size_t>(v.size(), 1) * sizeof(float)), v.data(),
        GL_STATIC_DRAW);
    static_vao = make_flat_vao(static_vbo);
  }

  void init(int trail_points) {
    mesh_prog = build_program(shaders::kMeshVertex, shaders::kMeshFragment);
    flat_prog = build_program(shaders::kFlatVertex, shaders::kFlatFragment);
    u_mesh_view_proj = gl_api().glGetUniformLocation(mesh_prog, "u_view_proj");
    u_light = gl_api().glGetUniformLocation(mesh_prog, "u_light_W");
    u_fill = gl_api().glGetUniformLocation(mesh_prog, "u_fill_W");
    u_flat_view_proj = gl_api().glGetUniformLocation(flat_prog, "u_view_proj");
    gl_api().glGenBuffers(1, &instance_vbo);
    meshes.push_back(upload(unit_sphere(20, 12), true));
    meshes.push_back(upload(unit_cube(), true));
    meshes.push_back(upload(unit_cylinder(20), true));
    for (const MeshData& m : spec.meshes) meshes.push_back(upload(from_mesh_data(m), false));
    assign_instances();
    build_static_scene();
    // Trails: per drone up to (points - 1) segments plus one to the current position.
    const std::size_t trail_verts = spec.drones.size() * static_cast<std::size_t>(trail_points) * 2;
    trail_vertices.assign(options.trails ? trail_verts * kFlatFloats : 0, 0.0f);
    gl_api().glGenBuffers(1, &trail_vbo);
    gl_api().glBindBuffer(GL_ARRAY_BUFFER, trail_vbo);
    gl_api().glBufferData(
        GL_ARRAY_BUFFER,
        static_cast<GLsizeiptr>(std::max<std::size_t>(trail_vertices.size(), 1) * sizeof(float)),
        nullptr, GL_DYNAMIC_DRAW);
    trail_vao = make_flat_vao(trail_vbo);
    if (gl_api().glGetError() != GL_NO_ERROR)
      throw RenderError("OpenGL error while uploading the scene");
  }

  void write_instance(int slot, const Vec3& p, const Quat& q, const Eigen::Matrix4f& shape_scale,
                      const Rgba& rgba, double enlarge = 1.0) {
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    pose.topLeftCorner<3, 3>() =
        static_cast<float>(enlarge) * q.normalized().toRotationMatrix().cast<float>();
    pose.topRightCorner<3, 1>() = p.cast<float>();
    const Eigen::Matrix4f m = pose * shape_scale;
    float* dst = instances.data() + static_cast<std::size_t>(slot) * kInstanceFloats;
    std::memcpy(dst, m.data(), 16 * sizeof(float));  // Eigen is column-major, as GL wants
    std::memcpy(dst + 16, rgba.data(), 4 * sizeof(float));
  }

  // Factor that makes a drone of radius r at p_W at least options.min_drone_px pixels in radius.
  double enlargement(const Camera& cam, double fy, const Vec3& forward, const Vec3& p_W,
                     double r) const {
    if (options.min_drone_px <= 0.0 || r <= 0.0) return 1.0;
    double px = fy * r;
    if (cam.projection == Projection::Perspective) {
      const double z = (p_W - cam.eye_W).dot(forward);
      if (z <= cam.near_m) return 1.0;
      px /= z;
    }
    return px >= options.min_drone_px ? 1.0 : options.min_drone_px / px;
  }

  void fill_instances(const SimState& state, const Camera& cam, int w, int h) {
    for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
      const bool live = i < state.obstacles.size();
      const Vec3& p = live ? state.obstacles[i].p_WO : spec.obstacles[i].p_WO;
      const Quat& q = live ? state.obstacles[i].q_WO : spec.obstacles[i].q_WO;
      write_instance(obstacle_slot[i], p, q, obstacle_scale[i], obstacle_rgba[i]);
    }
    if (!options.drones) return;
    const double fy = intrinsics(cam, w, h).fy;
    const Vec3 forward = pose_WC(cam).linear().col(2);
    for (std::size_t i = 0; i < spec.drones.size(); ++i) {
      const bool live = i < state.drones.size();
      const Vec3& p = live ? state.drones[i].p_WB : spec.drones[i].start_W;
      const Quat q = live ? state.drones[i].q_WB : Quat::Identity();
      write_instance(drone_slot[i], p, q, drone_scale[i], drone_rgba[i],
                     enlargement(cam, fy, forward, p, drone_radius[i]));
    }
  }

  void fill_trails(const Trails& trails, const SimState& state) {
    trail_vertex_count = 0;
    if (!options.trails || trail_vertices.empty()) return;
    float* out = trail_vertices.data();
    const std::size_t cap = trail_vertices.size() / kFlatFloats;
    auto emit = [&](const Vec3& p, const Eigen::Vector3f& c) {
      if (static_cast<std::size_t>(trail_vertex_count) >= cap) return;
      float* d = out + static_cast<std::size_t>(trail_vertex_count) * kFlatFloats;
      d[0] = static_cast<float>(p.x());
      d[1] = static_cast<float>(p.y());
      d[2] = static_cast<float>(p.z());
      d[3] = c.x();
      d[4] = c.y();
      d[5] = c.z();
      d[6] = 1.0f;
      ++trail_vertex_count;
    };
    const int nd = std::min(trails.drones(), static_cast<int>(spec.drones.size()));
    const int n = trails.size();
    for (int d = 0; d < nd; ++d) {
      const Eigen::Vector3f c = community_color(spec.drones[static_cast<std::size_t>(d)].community);
      const Eigen::Vector3f light = 0.55f * c + Eigen::Vector3f::Constant(0.45f);
      for (int i = 0; i + 1 < n; ++i) {
        emit(trails.point(d, i), light);
        emit(trails.point(d, i + 1), light);
      }
      if (n > 0 && d < static_cast<int>(state.drones.size())) {
        emit(trails.point(d, n - 1), light);
        emit(state.drones[static_cast<std::size_t>(d)].p_WB, light);
      }
    }
  }

  void draw(const SimState& state, const Trails& trails, const Camera& cam, int w, int h) {
    ctx.bind(w, h);
    last_cam = cam;
    last_w = w;
    last_h = h;
    const Eigen::Matrix4f vp =
        (projection_matrix(cam, static_cast<double>(w) / h) * view_matrix(cam)).cast<float>();
    gl_api().glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl_api().glClearDepth(1.0);
    gl_api().glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl_api().glEnable(GL_DEPTH_TEST);
    gl_api().glDepthFunc(GL_LESS);
    gl_api().glFrontFace(GL_CCW);
    gl_api().glCullFace(GL_BACK);

    gl_api().glUseProgram(flat_prog);
    gl_api().glUniformMatrix4fv(u_flat_view_proj, 1, GL_FALSE, vp.data());
    gl_api().glBindVertexArray(static_vao);
    if (room_faces.count > 0) {
      gl_api().glEnable(GL_CULL_FACE);
      gl_api().glDrawArrays(GL_TRIANGLES, room_faces.first, room_faces.count);
      gl_api().glDisable(GL_CULL_FACE);
    }
    if (grid_lines.count > 0) {
      // The visible faces of a convex room never overlap on screen, so lines lying on them need
      // no depth test (and no polygon offset that would bias the depth image). They write no
      // depth; everything drawn later covers them where it is in front.
      gl_api().glDisable(GL_DEPTH_TEST);
      gl_api().glDrawArrays(GL_LINES, grid_lines.first, grid_lines.count);
      gl_api().glEnable(GL_DEPTH_TEST);
    }
    if (goal_lines.count > 0) gl_api().glDrawArrays(GL_LINES, goal_lines.first, goal_lines.count);
    fill_trails(trails, state);
    if (trail_vertex_count > 0) {
      gl_api().glBindBuffer(GL_ARRAY_BUFFER, trail_vbo);
      gl_api().glBufferSubData(
          GL_ARRAY_BUFFER, 0,
          static_cast<GLsizeiptr>(trail_vertex_count) * kFlatFloats * sizeof(float),
          trail_vertices.data());
      gl_api().glBindVertexArray(trail_vao);
      gl_api().glDrawArrays(GL_LINES, 0, trail_vertex_count);
    }

    fill_instances(state, cam, w, h);
    if (!instances.empty()) {
      gl_api().glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
      gl_api().glBufferSubData(GL_ARRAY_BUFFER, 0,
                               static_cast<GLsizeiptr>(instances.size() * sizeof(float)),
                               instances.data());
    }
    gl_api().glUseProgram(mesh_prog);
    gl_api().glUniformMatrix4fv(u_mesh_view_proj, 1, GL_FALSE, vp.data());
    const Eigen::Vector3f light = Eigen::Vector3f(0.3f, 0.5f, 1.0f).normalized();
    gl_api().glUniform3fv(u_light, 1, light.data());
    const Eigen::Vector3f fill = Eigen::Vector3f(-0.4f, -0.6f, -0.2f).normalized();
    gl_api().glUniform3fv(u_fill, 1, fill.data());
    constexpr GLsizei kStride = kInstanceFloats * sizeof(float);
    for (const Group& g : groups) {
      const MeshGpu& m = meshes[static_cast<std::size_t>(g.mesh)];
      if (m.index_count == 0) continue;
      gl_api().glBindVertexArray(m.vao);
      gl_api().glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
      for (int k = 0; k < 5; ++k) {
        const std::size_t offset =
            (static_cast<std::size_t>(g.first) * kInstanceFloats + 4 * k) * sizeof(float);
        gl_api().glVertexAttribPointer(2 + k, 4, GL_FLOAT, GL_FALSE, kStride,
                                       reinterpret_cast<const void*>(offset));
      }
      if (m.cull) gl_api().glEnable(GL_CULL_FACE);
      gl_api().glDrawElementsInstanced(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr,
                                       g.count);
      if (m.cull) gl_api().glDisable(GL_CULL_FACE);
    }
    gl_api().glBindVertexArray(0);
    gl_api().glFinish();
  }

  void depth(DepthImage& out) {
    const int w = last_w, h = last_h;
    out.resize(w, h);
    if (w == 0) return;
    ctx.bind(w, h);  // another renderer's context may be current
    depth_raw.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    gl_api().glPixelStorei(GL_PACK_ALIGNMENT, 4);
    gl_api().glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth_raw.data());
    const double n = last_cam.near_m, f = last_cam.far_m;
    const bool persp = last_cam.projection == Projection::Perspective;
    for (int y = 0; y < h; ++y) {
      const float* src =
          depth_raw.data() + static_cast<std::size_t>(h - 1 - y) * w;  // GL: bottom-up
      float* dst = out.z_m.data() + static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        const double d = src[x];
        if (d >= 1.0) {
          dst[x] = 0.0f;  // no return
        } else if (persp) {
          dst[x] = static_cast<float>(2.0 * n * f / (f + n - (2.0 * d - 1.0) * (f - n)));
        } else {
          dst[x] = static_cast<float>(n + d * (f - n));
        }
      }
    }
  }
};

Renderer::Renderer(const WorldSpec& spec, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(spec, options)),
      trails_(static_cast<int>(spec.drones.size()),
              trail_capacity(static_cast<int>(spec.drones.size()), options.trail_points),
              options.trail_interval_s) {
  impl_->init(trail_capacity(static_cast<int>(spec.drones.size()), options.trail_points));
}

Renderer::~Renderer() = default;

void Renderer::render(const SimState& state, const Camera& cam, int width, int height) {
  impl_->draw(state, trails_, cam, width, height);
}

void Renderer::read_color(RgbaImage& out) const {
  out.resize(impl_->last_w, impl_->last_h);
  std::memcpy(out.rgba.data(), impl_->ctx.color(), out.rgba.size());
}

const std::uint8_t* Renderer::color_data() const {
  return impl_->ctx.color();
}

void Renderer::read_depth(DepthImage& out) {
  impl_->depth(out);
}

const char* Renderer::gl_renderer_name() const {
  return impl_->ctx.renderer_name();
}

}  // namespace cmasim::render
