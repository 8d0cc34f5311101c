// Camera geometry against closed forms, and projection against what the renderer draws.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cmasim/render/camera.hpp"
#include "cmasim/render/renderer.hpp"
#include "test_scenes.hpp"

namespace cmasim::render {
namespace {

TEST(Camera, IntrinsicsFollowFromFieldOfView) {
  Camera cam;
  cam.fov_y_deg = 60.0;
  const Intrinsics k = intrinsics(cam, 640, 480);
  // fy = (h / 2) / tan(fov / 2) = 240 / tan(30 deg).
  EXPECT_NEAR(k.fy, 240.0 / std::tan(std::numbers::pi / 6.0), 1e-9);
  EXPECT_DOUBLE_EQ(k.fx, k.fy);
  EXPECT_DOUBLE_EQ(k.cx, 320.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
}

TEST(Camera, ProjectionMatchesPinholeModel) {
  Camera cam;
  cam.eye_W = Vec3(0, 0, 0);
  cam.target_W = Vec3(0, 1, 0);  // looking along +y_W, z_W up: C x = +x_W, y = -z_W
  cam.up_W = Vec3::UnitZ();
  cam.fov_y_deg = 90.0;  // fy = h / 2
  const auto on_axis = project(cam, 100, 80, Vec3(0, 5, 0));
  ASSERT_TRUE(on_axis);
  EXPECT_NEAR(on_axis->u, 50.0, 1e-9);
  EXPECT_NEAR(on_axis->v, 40.0, 1e-9);
  EXPECT_NEAR(on_axis->z_m, 5.0, 1e-12);
  // 1 m right and 1 m up at 2 m: u = cx + fx / 2, v = cy - fy / 2.
  const auto off = project(cam, 100, 80, Vec3(1, 2, 1));
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->u, 50.0 + 40.0 / 2.0, 1e-9);
  EXPECT_NEAR(off->v, 40.0 - 40.0 / 2.0, 1e-9);
  EXPECT_FALSE(project(cam, 100, 80, Vec3(0, -1, 0)));  // behind
}

TEST(Camera, TopCameraHasXRightYUp) {
  const WorldSpec w = test::small_world();
  const Camera cam = top_camera(w, 4.0 / 3.0);
  const auto a = project(cam, 128, 96, Vec3(1, 1, 0));
  const auto b = project(cam, 128, 96, Vec3(2, 2, 0));
  ASSERT_TRUE(a && b);
  EXPECT_GT(b->u, a->u);
  EXPECT_LT(b->v, a->v);
  // Orthographic: a metre is the same number of pixels in x and y.
  EXPECT_NEAR(b->u - a->u, a->v - b->v, 1e-9);
  // The arena centre is the image centre.
  const auto c = project(cam, 128, 96, 0.5 * w.arena.size);
  EXPECT_NEAR(c->u, 64.0, 1e-9);
  EXPECT_NEAR(c->v, 48.0, 1e-9);
}

TEST(Camera, OverviewSeesEveryArenaCorner) {
  WorldSpec w;
  w.arena.size = Vec3(24, 18, 10);
  const Camera cam = overview_camera(w, 640.0 / 480.0);
  for (int i = 0; i < 8; ++i) {
    const Vec3 c((i & 1) ? 24 : 0, (i & 2) ? 18 : 0, (i & 4) ? 10 : 0);
    const auto p = project(cam, 640, 480, c);
    ASSERT_TRUE(p);
    EXPECT_GE(p->u, 0.0);
    EXPECT_LE(p->u, 640.0);
    EXPECT_GE(p->v, 0.0);
    EXPECT_LE(p->v, 480.0);
    EXPECT_GT(p->z_m, cam.near_m);
    EXPECT_LT(p->z_m, cam.far_m);
  }
}

TEST(Camera, NamesResolve) {
  WorldSpec w = test::small_world();
  CameraSpec cs;
  cs.name = "door";
  w.render.cameras.push_back(cs);
  EXPECT_EQ(find_camera(w, "overview")->kind, CameraRef::Kind::Overview);
  EXPECT_EQ(find_camera(w, "top")->kind, CameraRef::Kind::Top);
  EXPECT_EQ(find_camera(w, "follow")->index, 0);
  EXPECT_EQ(find_camera(w, "follow:beta")->index, 1);
  EXPECT_EQ(find_camera(w, "door")->kind, CameraRef::Kind::Spec);
  EXPECT_FALSE(find_camera(w, "follow:gamma"));
  EXPECT_FALSE(find_camera(w, "nope"));
}

// Centroid of the pixels that differ from the white background.
Eigen::Vector2d centroid_of_drawn(const RgbaImage& img, int* count) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;
      sum += Eigen::Vector2d(x + 0.5, y + 0.5);
      ++n;
    }
  }
  *count = n;
  return n > 0 ? Eigen::Vector2d(sum / n) : sum;
}

TEST(Camera, SphereLandsOnProjectedPixel) {
  const Vec3 p_W(6.5, 3.0, 4.0);
  const WorldSpec w = test::sphere_world(p_W, 0.3);
  RenderOptions opt;
  opt.arena = false;
  Renderer r(w, opt);
  Camera cam;
  cam.eye_W = Vec3(2, -4, 6);
  cam.target_W = Vec3(5, 5, 5);  // the sphere is off-centre, up-right... wherever it falls
  cam.fov_y_deg = 50.0;
  cam.far_m = 50.0;
  const int W = 160, H = 120;
  r.render(test::initial_state(w), cam, W, H);
  RgbaImage img;
  r.read_color(img);
  int n = 0;
  const Eigen::Vector2d c = centroid_of_drawn(img, &n);
  const auto expect = project(cam, W, H, p_W);
  ASSERT_TRUE(expect);
  ASSERT_GT(n, 20);
  // The projected disc of a sphere off the optical axis is an ellipse whose centre moves away
  // from the projected centre by a fraction of a pixel at this size; 0.5 px bounds it.
  EXPECT_NEAR(c.x(), expect->u, 0.5);
  EXPECT_NEAR(c.y(), expect->v, 0.5);
  // And the disc's area is about pi (fx r / Z)^2.
  const double rad_px = intrinsics(cam, W, H).fx * 0.3 / expect->z_m;
  EXPECT_NEAR(n, std::numbers::pi * rad_px * rad_px, 0.12 * std::numbers::pi * rad_px * rad_px);
}

}  // namespace
}  // namespace cmasim::render
