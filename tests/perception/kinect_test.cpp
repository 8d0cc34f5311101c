// The sensor's geometry: pixel convention, intrinsics, projection, and depth of a known floor.
#include <gtest/gtest.h>

#include <cmath>

#include "cmasim/perception/depth_sensor.hpp"
#include "cmasim/perception/kinect.hpp"
#include "cmasim/perception/paper_setup.hpp"

namespace cmasim::perception {
namespace {

// The conversion from the pixel-centre convention itself: perception_caster_tests Pinhole.*.
TEST(KinectIntrinsics, MatchThePublishedValues) {
  const Intrinsics k = kinect_v1_intrinsics();
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_DOUBLE_EQ(k.fx, 575.8157);
  EXPECT_DOUBLE_EQ(k.cx, 320.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
  EXPECT_NEAR(kinect_v1::kDisparityC, 345.49, 0.005);
  // The projector: the same focal length, wider, its principal point at its own centre.
  const Intrinsics p = kinect_v1_projector_intrinsics();
  EXPECT_DOUBLE_EQ(p.fx, k.fx);
  EXPECT_EQ(p.width, 768);
  EXPECT_DOUBLE_EQ(p.cx, 384.0);
  EXPECT_DOUBLE_EQ(p.cy, k.cy);
}

TEST(KinectIntrinsics, KnownPointProjectsWithinFiveHundredthsOfAPixel) {
  const WorldSpec w = paper::make_world({});
  const Eigen::Isometry3d T_WC = sensor_pose_WC(w.sensors[0]);
  // Looking straight down: x_C = +x_W, y_C = -y_W.
  EXPECT_NEAR((T_WC.linear().col(0) - Vec3::UnitX()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T_WC.linear().col(1) + Vec3::UnitY()).norm(), 0.0, 1e-12);
  const Intrinsics k = kinect_v1_intrinsics();
  for (const Vec3& p_W : {Vec3(1.2, 0.9, 0.0), Vec3(0.3, 1.5, 0.16), Vec3(2.1, 0.2, 0.0)}) {
    const Vec3 p_C = T_WC.inverse() * p_W;
    const PixelPoint hit = project(k, p_C);
    // The published pinhole model in its own pixel-centre convention (OpenNI/ROS: pixel i's
    // centre at i), converted to ours once, at the end.
    const double u_ros = kinect_v1::kCxPixelCentre + 575.8157 * p_C.x() / p_C.z();
    const double v_ros = kinect_v1::kCyPixelCentre + 575.8157 * p_C.y() / p_C.z();
    EXPECT_NEAR(hit.u, u_ros + 0.5, 0.05);
    EXPECT_NEAR(hit.v, v_ros + 0.5, 0.05);
    // And back: Eq. 8 at the true depth returns the point.
    EXPECT_NEAR((back_project(k, hit.u, hit.v, p_C.z()) - p_C).norm(), 0.0, 1e-9);
  }
}

TEST(KinectIntrinsics, RenderedSquareCentroidLandsOnItsProjectionWithinFiveHundredthsPx) {
  // A 20 cm square turned by atan(1/7) (so edge quantisation averages out) on a box top, at four
  // sub-pixel placements: the mean offset of the top face's pixel centroid from the projection
  // of its centre.
  double du = 0, dv = 0;
  for (int k = 0; k < 4; ++k) {
    paper::Setup s;
    s.obstacles_xy = {Eigen::Vector2d(0.83 + 0.0009 * (k & 1), 1.21 + 0.0009 * (k >> 1))};
    s.obstacle_side = 0.20;
    WorldSpec w = paper::make_world(s);
    w.obstacles[0].q_WO = Quat(Eigen::AngleAxisd(std::atan(1.0 / 7.0), Vec3::UnitZ()));
    DepthSensor sensor(w, 0);
    SimState st;
    st.obstacles.push_back({w.obstacles[0].p_WO, w.obstacles[0].q_WO, Vec3::Zero(), Vec3::Zero()});
    DepthFrame f;
    sensor.capture(st, 0, f);
    const double top = 2.10 - 0.16;
    double su = 0, sv = 0;
    int n = 0;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x)
        if (std::abs(f.at(x, y) - top) < 0.0005) {  // the top face only
          su += x + 0.5;
          sv += y + 0.5;
          ++n;
        }
    ASSERT_GT(n, 1000);
    const PixelPoint hit = project(
        sensor.intrinsics(), sensor.pose_WC().inverse() * (w.obstacles[0].p_WO + Vec3(0, 0, 0.08)));
    du += su / n - hit.u;
    dv += sv / n - hit.v;
  }
  EXPECT_NEAR(du / 4, 0.0, 0.05);
  EXPECT_NEAR(dv / 4, 0.0, 0.05);
}

TEST(KinectDepth, FlatFloorAtTwoPointOneReadsWithinATenthOfAMillimetre) {
  const WorldSpec w = paper::make_world({});
  DepthSensor sensor(w, 0);
  SimState st;
  DepthFrame f;
  sensor.capture(st, 0, f);
  double worst = 0.0;
  int returns = 0;
  for (float z : f.z_m) {
    if (z == 0.0f) continue;
    ++returns;
    worst = std::max(worst, std::abs(z - 2.10));
  }
  EXPECT_EQ(returns, 640 * 480);  // the whole image sees the floor (it is 2.33 x 1.75 m)
  EXPECT_LT(worst, 1e-4);
  // The empty-room background agrees.
  for (float b : sensor.background()) ASSERT_NEAR(b, 2.10, 1e-4);
}

TEST(KinectDepth, RangeCutsNearAndFar) {
  const WorldSpec w = paper::make_world({});
  DepthSensor sensor(w, 0);
  std::vector<float> z = {0.5f, 0.79f, 0.8f, 2.0f, 4.0f, 4.01f, 7.0f};
  sensor.apply_range(z);
  EXPECT_EQ(z, (std::vector<float>{0.0f, 0.0f, 0.8f, 2.0f, 4.0f, 0.0f, 0.0f}));
}

}  // namespace
}  // namespace cmasim::perception
