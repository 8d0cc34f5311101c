// Z-depth readback in metres against hand-derived distances.
#include <gtest/gtest.h>

#include <cmath>

#include "cmasim/render/camera.hpp"
#include "cmasim/render/renderer.hpp"
#include "test_scenes.hpp"

namespace cmasim::render {
namespace {

RenderOptions bare() {
  RenderOptions o;
  o.drones = false;
  o.trails = false;
  o.goals = false;
  return o;
}

TEST(Depth, WallFacingTheCameraReadsItsDistance) {
  WorldSpec w;
  w.arena.size = Vec3(10, 10, 10);
  Renderer r(w, bare());
  Camera cam;
  cam.eye_W = Vec3(5, 1, 5);
  cam.target_W = Vec3(5, 10, 5);  // the wall y = 10 is 9 m away, perpendicular to the axis
  cam.fov_y_deg = 40.0;           // narrow enough that only that wall is seen
  cam.near_m = 0.05;
  cam.far_m = 30.0;
  r.render(test::initial_state(w), cam, 64, 48);
  DepthImage d;
  r.read_depth(d);
  ASSERT_EQ(d.width, 64);
  ASSERT_EQ(d.height, 48);
  double worst = 0.0;
  for (float z : d.z_m) worst = std::max(worst, std::abs(z - 9.0));
  EXPECT_LT(worst, 1e-3);  // Z-depth, not ray length: the same over the whole plane
}

TEST(Depth, TiltedFloorMatchesRayIntersection) {
  WorldSpec w;
  w.arena.size = Vec3(20, 20, 10);
  Renderer r(w, bare());
  Camera cam;
  cam.eye_W = Vec3(10, 2, 3);
  cam.target_W = Vec3(10, 8, 0);  // looking down at the floor
  cam.fov_y_deg = 40.0;
  cam.far_m = 40.0;
  const int W = 80, H = 60;
  r.render(test::initial_state(w), cam, W, H);
  DepthImage d;
  r.read_depth(d);
  const Intrinsics k = intrinsics(cam, W, H);
  const Eigen::Isometry3d T = pose_WC(cam);
  int checked = 0;
  for (int y = 0; y < H; y += 7) {
    for (int x = 0; x < W; x += 9) {
      // The ray through the pixel centre, scaled to unit Z, meets z_W = 0 at Z = -eye_z / dz.
      const Vec3 ray_C((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0);
      const Vec3 ray_W = T.linear() * ray_C;
      if (ray_W.z() >= -1e-3) continue;
      const double Z = -cam.eye_W.z() / ray_W.z();
      const Vec3 hit = cam.eye_W + Z * ray_W;
      if (hit.x() < 0.5 || hit.x() > 19.5 || hit.y() < 0.5 || hit.y() > 19.5) continue;
      EXPECT_NEAR(d.at(x, y), Z, 1e-3) << "pixel " << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(Depth, OrthographicTopViewSeesTheFloorAtEyeHeight) {
  WorldSpec w;
  w.arena.size = Vec3(6, 4, 3);
  Renderer r(w, bare());
  const Camera cam = top_camera(w, 64.0 / 48.0);
  r.render(test::initial_state(w), cam, 64, 48);
  DepthImage d;
  r.read_depth(d);
  // The ceiling faces into the room, so from above it is culled; the floor is at eye z.
  EXPECT_NEAR(d.at(32, 24), cam.eye_W.z(), 1e-3);
  EXPECT_NEAR(d.at(20, 30), cam.eye_W.z(), 1e-3);
}

TEST(Depth, SphereFrontAndNoReturn) {
  const WorldSpec w = test::sphere_world(Vec3(5, 5, 5), 0.5);
  RenderOptions o = bare();
  o.arena = false;
  Renderer r(w, o);
  Camera cam;
  cam.eye_W = Vec3(5, 1, 5);
  cam.target_W = Vec3(5, 5, 5);
  cam.fov_y_deg = 30.0;
  cam.far_m = 20.0;
  r.render(test::initial_state(w), cam, 65, 49);  // odd size: a pixel centre on the axis
  DepthImage d;
  r.read_depth(d);
  // On the axis the nearest point of the sphere is 4 - 0.5 m away. The UV sphere (poles on z,
  // 20 slices, 12 stacks) has a vertex exactly at (0, -r, 0), where the axis meets it.
  EXPECT_NEAR(d.at(32, 24), 3.5, 1e-3);
  EXPECT_EQ(d.at(0, 0), 0.0f);  // background: no return
}

}  // namespace
}  // namespace cmasim::render
