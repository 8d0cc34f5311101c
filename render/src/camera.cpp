// Camera geometry: look-at frames, OpenGL matrices, intrinsics and the built-in cameras.
#include "cmasim/render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace cmasim::render {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Rotation whose columns are C's axes in W: x right, y down, z forward.
Eigen::Matrix3d rotation_WC(const Camera& cam) {
  Vec3 f = cam.target_W - cam.eye_W;
  if (f.norm() < 1e-12) f = -Vec3::UnitZ();
  f.normalize();
  Vec3 up = cam.up_W;
  if (up.cross(f).norm() < 1e-9) up = std::abs(f.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitY();
  const Vec3 s = f.cross(up).normalized();  // right
  const Vec3 u = s.cross(f);                // true up
  Eigen::Matrix3d R;
  R.col(0) = s;
  R.col(1) = -u;
  R.col(2) = f;
  return R;
}

std::array<Vec3, 8> arena_corners(const WorldSpec& spec) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[i] = Vec3((i & 1) ? spec.arena.size.x() : 0.0, (i & 2) ? spec.arena.size.y() : 0.0,
                (i & 4) ? spec.arena.size.z() : 0.0);
  }
  return c;
}

double farthest_corner(const WorldSpec& spec, const Vec3& eye_W) {
  double d = 0.0;
  for (const Vec3& c : arena_corners(spec)) d = std::max(d, (c - eye_W).norm());
  return d;
}

}  // namespace

Eigen::Isometry3d pose_WC(const Camera& cam) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_WC(cam);
  T.translation() = cam.eye_W;
  return T;
}

Eigen::Matrix4d view_matrix(const Camera& cam) {
  // GL eye frame E: x right, y up, z backward = C rotated by pi about x.
  const Eigen::Matrix3d R_WC = rotation_WC(cam);
  Eigen::Matrix3d R_EW = R_WC.transpose();
  R_EW.row(1) *= -1.0;
  R_EW.row(2) *= -1.0;
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.topLeftCorner<3, 3>() = R_EW;
  V.topRightCorner<3, 1>() = -R_EW * cam.eye_W;
  return V;
}

Eigen::Matrix4d projection_matrix(const Camera& cam, double aspect) {
  const double n = cam.near_m, f = cam.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  if (cam.projection == Projection::Perspective) {
    const double t = 1.0 / std::tan(0.5 * cam.fov_y_deg * kDegToRad);
    P(0, 0) = t / aspect;
    P(1, 1) = t;
    P(2, 2) = -(f + n) / (f - n);
    P(2, 3) = -2.0 * f * n / (f - n);
    P(3, 2) = -1.0;
  } else {
    const double hh = cam.ortho_half_height, hw = hh * aspect;
    P(0, 0) = 1.0 / hw;
    P(1, 1) = 1.0 / hh;
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
  }
  return P;
}

Intrinsics intrinsics(const Camera& cam, int width, int height) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  if (cam.projection == Projection::Perspective) {
    k.fy = 0.5 * height / std::tan(0.5 * cam.fov_y_deg * kDegToRad);
  } else {
    k.fy = 0.5 * height / cam.ortho_half_height;
  }
  k.fx = k.fy;  // square pixels: the horizontal extent follows from the aspect ratio
  return k;
}

std::optional<PixelHit> project(const Camera& cam, int width, int height, const Vec3& p_W) {
  const Vec3 p_C = pose_WC(cam).inverse() * p_W;
  const Intrinsics k = intrinsics(cam, width, height);
  PixelHit hit;
  hit.z_m = p_C.z();
  if (cam.projection == Projection::Perspective) {
    if (p_C.z() <= 1e-9) return std::nullopt;
    hit.u = k.cx + k.fx * p_C.x() / p_C.z();
    hit.v = k.cy + k.fy * p_C.y() / p_C.z();
  } else {
    hit.u = k.cx + k.fx * p_C.x();
    hit.v = k.cy + k.fy * p_C.y();
  }
  return hit;
}

Camera overview_camera(const WorldSpec& spec, double aspect) {
  // From the low-y side, a little to the low-x side, 35 deg up: x runs roughly left to right.
  const Vec3 size = spec.arena.size;
  const Vec3 centre = 0.5 * size;
  const double az = -110.0 * kDegToRad, el = 35.0 * kDegToRad;
  const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  Camera cam;
  cam.projection = Projection::Perspective;
  cam.fov_y_deg = 45.0;
  cam.target_W = centre;
  cam.up_W = Vec3::UnitZ();
  const auto corners = arena_corners(spec);
  // The smallest distance at which every arena corner is inside 92% of the image.
  auto fits = [&](double dist) {
    cam.eye_W = centre + dist * dir;
    cam.near_m = 0.05;
    cam.far_m = 1e6;
    const Eigen::Matrix4d PV = projection_matrix(cam, aspect) * view_matrix(cam);
    for (const Vec3& c : corners) {
      const Eigen::Vector4d clip = PV * c.homogeneous();
      if (clip.w() <= 0.1) return false;
      if (std::abs(clip.x() / clip.w()) > 0.92 || std::abs(clip.y() / clip.w()) > 0.92) {
        return false;
      }
    }
    return true;
  };
  const double r = 0.5 * std::max(size.norm(), 1e-3);
  double lo = r, hi = 50.0 * r;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  cam.eye_W = centre + hi * dir;
  cam.near_m = std::max(0.05, 0.02 * hi);
  cam.far_m = farthest_corner(spec, cam.eye_W) * 1.05 + 1.0;
  return cam;
}

Camera top_camera(const WorldSpec& spec, double aspect) {
  const Vec3 size = spec.arena.size;
  Camera cam;
  cam.projection = Projection::Orthographic;
  cam.eye_W = Vec3(0.5 * size.x(), 0.5 * size.y(), size.z() + 1.0);
  cam.target_W = Vec3(0.5 * size.x(), 0.5 * size.y(), 0.0);
  cam.up_W = Vec3::UnitY();  // x_W to the right, y_W up, like a 2D plot
  cam.ortho_half_height = 1.04 * std::max(0.5 * size.y(), 0.5 * size.x() / aspect);
  cam.near_m = 0.5;
  cam.far_m = size.z() + 2.0;
  return cam;
}

Camera follow_camera(const WorldSpec& spec, const SimState& state, int community) {
  Vec3 centroid = Vec3::Zero();
  int n = 0;
  const std::size_t nd = std::min(spec.drones.size(), state.drones.size());
  for (std::size_t i = 0; i < nd; ++i) {
    if (spec.drones[i].community != community) continue;
    centroid += state.drones[i].p_WB;
    ++n;
  }
  const bool valid = community >= 0 && community < static_cast<int>(spec.communities.size());
  if (n == 0) {
    centroid = valid ? spec.communities[community].start_W : 0.5 * spec.arena.size;
  } else {
    centroid /= n;
  }
  double spread = 0.0;
  for (std::size_t i = 0; i < nd; ++i) {
    if (spec.drones[i].community != community) continue;
    spread = std::max(spread, (state.drones[i].p_WB - centroid).norm());
  }
  double radius = 0.1;
  if (valid) {
    const CommunitySpec& cs = spec.communities[community];
    if (cs.model >= 0 && cs.model < static_cast<int>(spec.models.size())) {
      radius = std::max(radius, spec.models[cs.model].collision_radius);
    }
  }
  // Behind the community along its (constant) start->goal heading, so the view does not spin.
  Vec3 heading =
      valid ? Vec3(spec.communities[community].goal_W - spec.communities[community].start_W)
            : Vec3::UnitX();
  heading.z() = 0.0;
  if (heading.norm() < 1e-9) heading = Vec3::UnitX();
  heading.normalize();
  const double dist = std::max(1.5, 2.5 * spread + 10.0 * radius);
  Camera cam;
  cam.projection = Projection::Perspective;
  cam.fov_y_deg = 60.0;
  cam.target_W = centroid;
  cam.eye_W = centroid - dist * heading + Vec3(0.0, 0.0, 0.6 * dist);
  cam.up_W = Vec3::UnitZ();
  cam.near_m = 0.05;
  cam.far_m = farthest_corner(spec, cam.eye_W) * 1.05 + 1.0;
  return cam;
}

Camera spec_camera(const WorldSpec& spec, const CameraSpec& cs) {
  Camera cam;
  cam.projection = Projection::Perspective;
  cam.eye_W = cs.position_W;
  cam.target_W = cs.look_at_W;
  cam.up_W = Vec3::UnitZ();
  cam.fov_y_deg = std::clamp(cs.fov_deg, 1.0, 170.0);
  cam.near_m = 0.05;
  cam.far_m = farthest_corner(spec, cam.eye_W) * 1.05 + 1.0;
  return cam;
}

std::optional<CameraRef> find_camera(const WorldSpec& spec, std::string_view name) {
  for (std::size_t i = 0; i < spec.render.cameras.size(); ++i) {
    if (spec.render.cameras[i].name == name) {
      return CameraRef{CameraRef::Kind::Spec, static_cast<int>(i)};
    }
  }
  if (name == "overview") return CameraRef{CameraRef::Kind::Overview, 0};
  if (name == "top") return CameraRef{CameraRef::Kind::Top, 0};
  if (name == "follow") {
    if (spec.communities.empty()) return std::nullopt;
    return CameraRef{CameraRef::Kind::Follow, 0};
  }
  constexpr std::string_view kFollow = "follow:";
  if (name.substr(0, kFollow.size()) == kFollow) {
    const std::string_view community = name.substr(kFollow.size());
    for (std::size_t i = 0; i < spec.communities.size(); ++i) {
      if (spec.communities[i].name == community) {
        return CameraRef{CameraRef::Kind::Follow, static_cast<int>(i)};
      }
    }
  }
  return std::nullopt;
}

std::vector<std::string> camera_names(const WorldSpec& spec) {
  std::vector<std::string> names{"overview", "top"};
  if (!spec.communities.empty()) names.emplace_back("follow");
  for (const CommunitySpec& c : spec.communities) names.push_back("follow:" + c.name);
  for (const CameraSpec& c : spec.render.cameras) names.push_back(c.name);
  return names;
}

Camera make_camera(const WorldSpec& spec, const SimState& state, const CameraRef& ref,
                   double aspect) {
  switch (ref.kind) {
    case CameraRef::Kind::Overview:
      return overview_camera(spec, aspect);
    case CameraRef::Kind::Top:
      return top_camera(spec, aspect);
    case CameraRef::Kind::Follow:
      return follow_camera(spec, state, ref.index);
    case CameraRef::Kind::Spec:
      break;
  }
  return spec_camera(spec, spec.render.cameras[static_cast<std::size_t>(ref.index)]);
}

}  // namespace cmasim::render
