// The caster against what the OSMesa renderer draws (render::Renderer::read_depth) for the same
// world, camera and image size, goal markers and trails off (they write depth in the renderer
// but are not physical).
//
// What is compared, pixel by pixel:
//  - silhouette pixels are left out: those whose 3 x 3 neighbourhood, in either image, holds a
//    return next to no return or a depth step of more than 3 %;
//  - on flat surfaces (arena, boxes, meshes; everywhere the caster's image does not change when
//    the spheres, cylinders and disc drones are removed) the two agree to the depth buffer's
//    precision: |dZ| <= 4 quanta of the 24-bit buffer, Z^2 (f - n) / (f n) 2^-24, + 2e-6 Z
//    (llvmpipe interpolates depth in float), on >= 99 % of those pixels;
//  - on curved surfaces the renderer draws a 20 x 12 UV sphere and 20-sided cylinders inscribed
//    in the exact shapes the caster sees, so the caster reads nearer, by up to the facets'
//    sagitta s (0.0208 r for the sphere, 0.0123 r for a cylinder's side, 0 on a cap) along the
//    normal, which is at most s / cos(theta + 9 deg) along a ray at incidence theta to the exact
//    normal (a facet's normal is within 9 deg of the surface's). Each such pixel's hit point is
//    put on its body (the nearest surface of the curved bodies, analytically) to get theta;
//    pixels with theta <= 60 deg must satisfy 0 <= Z_gl - Z_cast <= flat tolerance +
//    s / cos(theta + 9 deg) on >= 95 % (the rest lie where a cap's 20-gon and the caster's circle
//    differ, next to a silhouette); grazing pixels (theta > 60 deg) are counted, not checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "caster_checks.hpp"
#include "cmasim/render/camera.hpp"
#include "cmasim/render/renderer.hpp"
#include "test_scenes.hpp"

namespace cmasim::perception {
namespace {

using namespace pinhole;

using render::test::initial_state;

constexpr double kPi = 3.14159265358979323846;

struct Agreement {
  int flat = 0, flat_ok = 0, curved = 0, curved_ok = 0, grazing = 0, silhouette = 0;
  int returns_differ = 0;
  double worst_flat = 0.0;  // [m]
};

Eigen::Isometry3d pose(const Vec3& p, const Quat& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

// A curved body as the caster sees it: a sphere (height 0) or a cylinder along z_B.
struct Curved {
  Eigen::Isometry3d T_WB;
  double r = 0.0, height = 0.0;
  bool sphere = false;
};

// Where a hit point p_W lies: on the curved body whose surface is nearest, with the outward
// normal there and the renderer's facet sagitta (0 on a cylinder's cap).
struct OnSurface {
  double distance = 1e9;  // [m] from that surface
  Vec3 n_W = Vec3::UnitZ();
  double sagitta = 0.0;  // [m]
};

OnSurface locate(const std::vector<Curved>& bodies, const Vec3& p_W) {
  OnSurface best;
  for (const Curved& b : bodies) {
    const Vec3 p = b.T_WB.inverse() * p_W;
    OnSurface o;
    if (b.sphere) {
      o.distance = std::abs(p.norm() - b.r);
      o.n_W = b.T_WB.linear() * p.normalized();
      o.sagitta = 0.0208 * b.r;
    } else {
      const double side = std::hypot(p.x(), p.y()) - b.r, cap = std::abs(p.z()) - 0.5 * b.height;
      o.distance = std::abs(std::max(side, cap));
      if (side > cap) {
        o.n_W = b.T_WB.linear() * Vec3(p.x(), p.y(), 0.0).normalized();
        o.sagitta = 0.0123 * b.r;
      } else {
        o.n_W = b.T_WB.linear() * Vec3(0, 0, p.z() > 0 ? 1.0 : -1.0);
        o.sagitta = 0.0;
      }
    }
    if (o.distance < best.distance) best = o;
  }
  return best;
}

bool is_curved_body(const WorldSpec& w, int obstacle) {
  const ShapeKind s = w.obstacles[static_cast<std::size_t>(obstacle)].shape;
  return s == ShapeKind::Sphere || s == ShapeKind::Cylinder;
}

Agreement compare(const WorldSpec& w, const SimState& s, const render::Camera& cam, int W, int H) {
  render::RenderOptions ro;
  ro.goals = false;
  ro.trails = false;
  render::Renderer renderer(w, ro);
  renderer.render(s, cam, W, H);
  render::DepthImage gl;
  renderer.read_depth(gl);

  const render::Intrinsics rk = render::intrinsics(cam, W, H);
  const Intrinsics k{rk.fx, rk.fy, rk.cx, rk.cy, W, H};
  DepthCasterOptions o;
  o.near_m = cam.near_m;
  const Eigen::Isometry3d T_WC = render::pose_WC(cam);
  const std::vector<float> z = test::cast_once(w, s, T_WC, k, o);
  // The same world without its curved bodies (spheres, cylinders; drones as flat meshes only).
  WorldSpec flat_w = w;
  SimState flat_s = s;
  for (int i = static_cast<int>(w.obstacles.size()) - 1; i >= 0; --i) {
    if (!is_curved_body(w, i)) continue;
    flat_w.obstacles.erase(flat_w.obstacles.begin() + i);
    flat_s.obstacles.erase(flat_s.obstacles.begin() + i);
  }
  for (int i = static_cast<int>(w.drones.size()) - 1; i >= 0; --i) {
    if (w.models[static_cast<std::size_t>(w.drones[i].model)].mesh >= 0) continue;
    flat_w.drones.erase(flat_w.drones.begin() + i);
    flat_s.drones.erase(flat_s.drones.begin() + i);
  }
  const std::vector<float> z_flat = test::cast_once(flat_w, flat_s, T_WC, k, o);
  std::vector<Curved> curved;
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    if (!is_curved_body(w, static_cast<int>(i))) continue;
    const ObstacleSpec& ob = w.obstacles[i];
    curved.push_back({pose(s.obstacles[i].p_WO, s.obstacles[i].q_WO), ob.radius, ob.height,
                      ob.shape == ShapeKind::Sphere});
  }
  for (std::size_t i = 0; i < w.drones.size(); ++i) {
    const VehicleModel& m = w.models[static_cast<std::size_t>(w.drones[i].model)];
    if (m.mesh >= 0) continue;
    curved.push_back(
        {pose(s.drones[i].p_WB, s.drones[i].q_WB), m.collision_radius, m.collision_height, false});
  }

  auto at = [W](const std::vector<float>& img, int i, int j) {
    return img[static_cast<std::size_t>(j) * W + i];
  };
  auto step = [&](const std::vector<float>& img, int i, int j) {
    const float c = at(img, i, j);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int x = std::clamp(i + di, 0, W - 1), y = std::clamp(j + dj, 0, H - 1);
        const float v = at(img, x, y);
        if ((v == 0.0f) != (c == 0.0f)) return true;
        if (c > 0.0f && std::abs(v - c) > 0.03f * c) return true;
      }
    }
    return false;
  };
  const double n = cam.near_m, f = cam.far_m;
  Agreement a;
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const double zc = at(z, i, j), zg = at(gl.z_m, i, j);
      if ((zc == 0.0) != (zg == 0.0)) ++a.returns_differ;
      if (step(z, i, j) || step(gl.z_m, i, j)) {
        ++a.silhouette;
        continue;
      }
      if (zc == 0.0 && zg == 0.0) continue;
      const double quantum = zc * zc * (f - n) / (f * n) * std::ldexp(1.0, -24);
      const double tol = 4.0 * quantum + 2e-6 * zc;
      if (at(z_flat, i, j) == at(z, i, j)) {
        ++a.flat;
        a.worst_flat = std::max(a.worst_flat, std::abs(zg - zc));
        a.flat_ok += std::abs(zg - zc) <= tol;
      } else {
        const PixelPoint p = pixel_centre(i, j);
        const Vec3 ray_W = T_WC.linear() * ray_C(k, p.u, p.v);
        const OnSurface on = locate(curved, T_WC * (zc * ray_C(k, p.u, p.v)));
        const double theta = std::acos(std::min(1.0, std::abs(on.n_W.dot(ray_W.normalized()))));
        if (theta > kPi / 3.0) {
          ++a.grazing;
          continue;
        }
        ++a.curved;
        const double excess = on.sagitta / std::cos(theta + kPi / 20.0);
        a.curved_ok += zg - zc >= -tol && zg - zc <= tol + excess;
      }
    }
  }
  return a;
}

void expect_agreement(const Agreement& a, int pixels) {
  EXPECT_GE(a.flat_ok, 0.99 * a.flat)
      << a.flat_ok << " of " << a.flat << " flat pixels agree; worst " << a.worst_flat << " m";
  EXPECT_GE(a.curved_ok, 0.95 * a.curved) << a.curved_ok << " of " << a.curved << " curved pixels";
  EXPECT_GT(a.curved, pixels / 200);  // the curved check has something to check
  EXPECT_LE(a.silhouette, pixels / 10);
  EXPECT_GT(a.flat, pixels / 2);
  std::printf(
      "flat %d (%d ok, worst %.2e m), curved %d (%d ok), grazing %d, silhouette %d, returns "
      "differ %d\n",
      a.flat, a.flat_ok, a.worst_flat, a.curved, a.curved_ok, a.grazing, a.silhouette,
      a.returns_differ);
}

TEST(CasterVsRenderer, SmallWorldFromACorner) {
  const WorldSpec w = render::test::small_world();  // sphere, box, cylinder, mesh and disc drones
  SimState s = initial_state(w);
  s.drones[0].q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
  CameraSpec cs;
  cs.position_W = Vec3(0.3, 0.2, 2.2);
  cs.look_at_W = Vec3(2.5, 2.0, 0.4);
  cs.fov_deg = 60.0;
  const render::Camera cam = render::spec_camera(w, cs);
  expect_agreement(compare(w, s, cam, 320, 240), 320 * 240);
}

TEST(CasterVsRenderer, SmallWorldStraightDownKinectSized) {
  const WorldSpec w = render::test::small_world();
  SimState s = initial_state(w);
  s.obstacles[1].q_WO = Quat(Eigen::AngleAxisd(0.7, Vec3(0.2, 1, 0).normalized()));
  CameraSpec cs;
  cs.position_W = Vec3(2.0, 1.5, 2.4);
  cs.look_at_W = Vec3(2.0, 1.5, 0.0);
  cs.fov_deg = 45.26;  // fy = 575.8 at 480 px, as the Kinect
  const render::Camera cam = render::spec_camera(w, cs);
  expect_agreement(compare(w, s, cam, 640, 480), 640 * 480);
}

TEST(CasterVsRenderer, ProjectionConventionsAgree) {
  // The renderer's project() and the caster's pinhole model put a world point at the same place.
  const WorldSpec w = render::test::small_world();
  CameraSpec cs;
  cs.position_W = Vec3(0.3, 0.2, 2.2);
  cs.look_at_W = Vec3(2.5, 2.0, 0.4);
  const render::Camera cam = render::spec_camera(w, cs);
  const render::Intrinsics rk = render::intrinsics(cam, 640, 480);
  const Intrinsics k{rk.fx, rk.fy, rk.cx, rk.cy, 640, 480};
  for (const Vec3& p_W : {Vec3(1.0, 2.0, 0.8), Vec3(2.8, 1.0, 0.5), Vec3(3.9, 2.9, 0.0)}) {
    const auto hit = render::project(cam, 640, 480, p_W);
    ASSERT_TRUE(hit);
    const PixelPoint q = project(k, render::pose_WC(cam).inverse() * p_W);
    EXPECT_NEAR(q.u, hit->u, 1e-9);
    EXPECT_NEAR(q.v, hit->v, 1e-9);
  }
}

}  // namespace
}  // namespace cmasim::perception
