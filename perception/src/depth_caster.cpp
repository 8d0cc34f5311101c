// DepthCaster: the scene as a fixed list of bodies (compiled once from the WorldSpec, as the
// renderer chooses each obstacle's and drone's shape), a cached background image per camera
// pose (arena and static obstacles), and per cast one pass over each moving body's row spans.
#include "cmasim/perception/depth_caster.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "arena_depth.hpp"
#include "convex_shapes.hpp"
#include "mesh_raster.hpp"
#include "screen_rect.hpp"

namespace cmasim::perception {
namespace {

using detail::CastFrame;
using detail::PixelRect;
using detail::PixelSpans;
using pinhole::Intrinsics;
using pinhole::pixel_centre;
using pinhole::ray_C;

constexpr int kMaxImageSide = 16384;
// The renderer's smallest shape scale (renderer.cpp, assign_instances): sizes below are drawn
// at this size.
constexpr double kMinScale = 1e-6;

enum class Primitive : std::uint8_t { Sphere, Box, Cylinder, Mesh };

// One drawable body: its shape in its own frame B (O for an obstacle), where its pose comes from,
// and the box in B that holds it (for its screen rectangle).
struct Body {
  Primitive primitive = Primitive::Box;
  bool drone = false;        // pose from state.drones[index], else state.obstacles[index]
  bool fixed = false;        // a static obstacle (mass 0): part of the cached background
  int index = 0;             // into spec.drones or spec.obstacles
  Vec3 half = Vec3::Zero();  // box: half sizes; cylinder: (r, r, h/2); sphere: (r, r, r)
  int mesh = -1;             // spec.meshes index for Primitive::Mesh
  Vec3 box_centre_B = Vec3::Zero(), box_half_B = Vec3::Zero();
};

Vec3 at_least_min_scale(const Vec3& v) {
  return v.cwiseMax(Vec3::Constant(kMinScale));
}

// The box of a mesh's vertices, computed here rather than read from MeshData::aabb_*, so that
// a mesh whose bounds were not filled in (built in code) still gets a screen rectangle.
Body mesh_body(const MeshData& m, int mesh) {
  Body b;
  b.primitive = Primitive::Mesh;
  b.mesh = mesh;
  if (m.vertices.empty()) return b;  // nothing to draw: an empty rectangle's worth
  Vec3 lo = m.vertices.front(), hi = lo;
  for (const Vec3& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  b.box_centre_B = 0.5 * (lo + hi);
  b.box_half_B = 0.5 * (hi - lo);
  return b;
}

// What renderer.cpp's assign_instances draws for obstacle o.
Body obstacle_body(const WorldSpec& spec, const ObstacleSpec& o) {
  const bool mesh_ok = o.mesh >= 0 && o.mesh < static_cast<int>(spec.meshes.size());
  Body b;
  if (o.shape == ShapeKind::Mesh && mesh_ok) {
    b = mesh_body(spec.meshes[static_cast<std::size_t>(o.mesh)], o.mesh);
  } else if (o.shape == ShapeKind::Sphere) {
    b.primitive = Primitive::Sphere;
    b.half = Vec3::Constant(std::max(o.radius, kMinScale));
  } else if (o.shape == ShapeKind::Cylinder) {
    b.primitive = Primitive::Cylinder;
    b.half = at_least_min_scale(Vec3(o.radius, o.radius, o.height)).cwiseProduct(Vec3(1, 1, 0.5));
  } else {  // a box, or a mesh obstacle whose mesh is missing: the box of its size
    b.primitive = Primitive::Box;
    b.half = 0.5 * at_least_min_scale(o.size);
  }
  if (b.primitive != Primitive::Mesh) b.box_half_B = b.half;
  b.fixed = o.mass == 0.0;
  return b;
}

// What renderer.cpp's assign_instances draws for drone d: its model's mesh, else a disc.
Body drone_body(const WorldSpec& spec, const DroneSpec& d) {
  const bool model_ok = d.model >= 0 && d.model < static_cast<int>(spec.models.size());
  const VehicleModel* vm = model_ok ? &spec.models[static_cast<std::size_t>(d.model)] : nullptr;
  Body b;
  if (vm != nullptr && vm->mesh >= 0 && vm->mesh < static_cast<int>(spec.meshes.size())) {
    b = mesh_body(spec.meshes[static_cast<std::size_t>(vm->mesh)], vm->mesh);
  } else {
    const double r = vm != nullptr && vm->collision_radius > 0 ? vm->collision_radius : 0.1;
    const double h = vm != nullptr && vm->collision_height > 0 ? vm->collision_height : 0.3 * r;
    b.primitive = Primitive::Cylinder;
    b.half = at_least_min_scale(Vec3(r, r, h)).cwiseProduct(Vec3(1, 1, 0.5));
    b.box_half_B = b.half;
  }
  b.drone = true;
  return b;
}

struct Pose {
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
  bool operator==(const Pose& o) const { return p == o.p && q.coeffs() == o.q.coeffs(); }
};

}  // namespace

struct DepthCaster::Impl {
  const WorldSpec& spec;
  CastFrame frame;
  std::vector<double> ray_x, ray_y;
  std::vector<int> span_i0, span_i1;  // CastFrame's row-span scratch
  std::vector<Body> fixed_bodies, moving_bodies;
  std::vector<Pose> fixed_poses;  // the static bodies' poses baked into `background`
  std::vector<Pose> drawn_poses;  // those of the last background drawn (kept or not)
  std::vector<float> background;
  std::vector<Eigen::Vector3d> mesh_scratch;
  Eigen::Matrix4d background_T_WC = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d last_T_WC = Eigen::Matrix4d::Zero();  // the pose of the last cast
  bool background_valid = false;

  Impl(const WorldSpec& s, const Intrinsics& k, const DepthCasterOptions& o) : spec(s) {
    if (k.width < 1 || k.width > kMaxImageSide || k.height < 1 || k.height > kMaxImageSide) {
      throw std::invalid_argument("DepthCaster: image size must be 1 to 16384 px a side");
    }
    if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.fx) || !std::isfinite(k.fy) ||
        !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
      throw std::invalid_argument("DepthCaster: focal lengths must be finite and > 0");
    }
    if (!(o.near_m > 0.0) || !std::isfinite(o.near_m)) {
      throw std::invalid_argument("DepthCaster: near_m must be finite and > 0");
    }
    frame.k = k;
    frame.near_m = o.near_m;
    ray_x.resize(static_cast<std::size_t>(k.width));
    ray_y.resize(static_cast<std::size_t>(k.height));
    for (int i = 0; i < k.width; ++i) ray_x[i] = ray_C(k, pixel_centre(i, 0).u, 0.0).x();
    for (int j = 0; j < k.height; ++j) ray_y[j] = ray_C(k, 0.0, pixel_centre(0, j).v).y();
    frame.ray_x = ray_x.data();
    frame.ray_y = ray_y.data();
    span_i0.resize(static_cast<std::size_t>(k.height));
    span_i1.resize(static_cast<std::size_t>(k.height));
    frame.span_i0 = span_i0.data();
    frame.span_i1 = span_i1.data();
    background.assign(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height), 0.0f);
    for (std::size_t i = 0; i < spec.obstacles.size(); ++i) {
      Body b = obstacle_body(spec, spec.obstacles[i]);
      b.index = static_cast<int>(i);
      (b.fixed ? fixed_bodies : moving_bodies).push_back(b);
    }
    for (std::size_t i = 0; i < spec.drones.size(); ++i) {
      Body b = drone_body(spec, spec.drones[i]);
      b.index = static_cast<int>(i);
      moving_bodies.push_back(b);
    }
    fixed_poses.resize(fixed_bodies.size());
    drawn_poses.resize(fixed_bodies.size());
    std::size_t max_vertices = 0;
    for (const MeshData& m : spec.meshes) max_vertices = std::max(max_vertices, m.vertices.size());
    mesh_scratch.resize(max_vertices);
  }

  // The body's pose now; what the renderer uses when the state lacks it (fill_instances).
  Pose pose_of(const Body& b, const SimState& state) const {
    const auto i = static_cast<std::size_t>(b.index);
    if (b.drone) {
      if (i < state.drones.size()) return {state.drones[i].p_WB, state.drones[i].q_WB};
      return {spec.drones[i].start_W, Quat::Identity()};
    }
    if (i < state.obstacles.size()) return {state.obstacles[i].p_WO, state.obstacles[i].q_WO};
    return {spec.obstacles[i].p_WO, spec.obstacles[i].q_WO};
  }

  void draw(const Body& b, const Pose& pose, const Eigen::Isometry3d& T_CW) {
    Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
    T_WB.linear() = pose.q.normalized().toRotationMatrix();
    T_WB.translation() = pose.p;
    const Eigen::Isometry3d T_CB = T_CW * T_WB;
    if (b.primitive == Primitive::Sphere) {
      const Vec3 c_C = T_CB.translation();
      const PixelRect rect = detail::sphere_rect(frame, c_C, b.half.x());
      if (!rect.empty()) detail::cast_sphere(frame, detail::spans_of(frame, rect), c_C, b.half.x());
      return;
    }
    if (b.primitive == Primitive::Mesh) {  // culled by its box; each triangle finds its pixels
      if (!detail::box_rect(frame, T_CB, b.box_centre_B, b.box_half_B).empty()) {
        detail::raster_mesh(frame, spec.meshes[static_cast<std::size_t>(b.mesh)], T_CB,
                            mesh_scratch.data());
      }
      return;
    }
    const PixelSpans spans = detail::box_spans(frame, T_CB, b.box_centre_B, b.box_half_B);
    if (spans.empty()) return;
    const Eigen::Isometry3d T_BC = T_CB.inverse(Eigen::Isometry);
    if (b.primitive == Primitive::Box) {
      detail::cast_box(frame, spans, T_BC, b.half);
    } else {
      detail::cast_cylinder(frame, spans, T_BC, b.half.x(), b.half.z());
    }
  }

  bool background_current(const SimState& state, const Eigen::Isometry3d& T_WC) const {
    if (!background_valid || T_WC.matrix() != background_T_WC) return false;
    for (std::size_t i = 0; i < fixed_bodies.size(); ++i) {
      if (!(pose_of(fixed_bodies[i], state) == fixed_poses[i])) return false;
    }
    return true;
  }

  // The arena and the static bodies into z (every pixel written).
  void draw_background(const SimState& state, const Eigen::Isometry3d& T_WC,
                       const Eigen::Isometry3d& T_CW, float* z) {
    frame.z = z;
    detail::cast_arena(frame, spec.arena.size, T_WC);
    for (std::size_t i = 0; i < fixed_bodies.size(); ++i) {
      drawn_poses[i] = pose_of(fixed_bodies[i], state);
      draw(fixed_bodies[i], drawn_poses[i], T_CW);
    }
  }

  void cast(const SimState& state, const Eigen::Isometry3d& T_WC, std::span<float> z_out) {
    if (z_out.size() != background.size()) {
      throw std::invalid_argument("DepthCaster::cast: z_out must hold width * height floats");
    }
    const Eigen::Isometry3d T_CW = T_WC.inverse(Eigen::Isometry);
    if (background_current(state, T_WC)) {
      std::memcpy(z_out.data(), background.data(), background.size() * sizeof(float));
    } else {
      draw_background(state, T_WC, T_CW, z_out.data());
      // Kept for the next cast if the camera stands still (it has the pose of the last cast, or
      // nothing is kept yet); a camera that moves every frame would only pay for the copy.
      if (!background_valid || T_WC.matrix() == last_T_WC) {
        std::memcpy(background.data(), z_out.data(), background.size() * sizeof(float));
        std::copy(drawn_poses.begin(), drawn_poses.end(), fixed_poses.begin());
        background_T_WC = T_WC.matrix();
        background_valid = true;
      }
    }
    last_T_WC = T_WC.matrix();
    frame.z = z_out.data();
    for (const Body& b : moving_bodies) draw(b, pose_of(b, state), T_CW);
    frame.z = nullptr;
  }
};

DepthCaster::DepthCaster(const WorldSpec& spec, const Intrinsics& k,
                         const DepthCasterOptions& options)
    : impl_(std::make_unique<Impl>(spec, k, options)) {}
DepthCaster::~DepthCaster() = default;
DepthCaster::DepthCaster(DepthCaster&&) noexcept = default;
DepthCaster& DepthCaster::operator=(DepthCaster&&) noexcept = default;

void DepthCaster::cast(const SimState& state, const Eigen::Isometry3d& T_WC,
                       std::span<float> z_out) {
  impl_->cast(state, T_WC, z_out);
}

const pinhole::Intrinsics& DepthCaster::intrinsics() const {
  return impl_->frame.k;
}

std::size_t DepthCaster::pixel_count() const {
  return impl_->background.size();
}

}  // namespace cmasim::perception
