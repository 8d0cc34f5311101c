// The blob pipeline: connected components against OpenCV, detection rate, false blobs and
// centroid error under the realistic sensor, the self-filter, the top surface's position, and
// blobs cut off by the image edge.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cmasim/perception/blob_detector.hpp"
#include "cmasim/perception/depth_sensor.hpp"
#include "cmasim/perception/paper_setup.hpp"
#include "cmasim/spec/shape_geometry.hpp"

namespace cmasim::perception {
namespace {

TEST(ComponentLabeler, AgreesWithOpenCvOnRandomMasks) {
  const int w = 97, h = 61;
  Xoshiro256 r(3, 4);
  ComponentLabeler lab(w, h);
  for (int trial = 0; trial < 40; ++trial) {
    const double density = 0.2 + 0.02 * trial;
    cv::Mat m(h, w, CV_8U);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) m.at<std::uint8_t>(y, x) = r.uniform01() < density ? 255 : 0;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S) - 1;
    ASSERT_EQ(lab.label(m.data), n) << trial;
    // Same partition: a bijection between labels, and the same statistics.
    std::vector<int> map(static_cast<std::size_t>(n) + 1, -1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int a = lab.labels()[static_cast<std::size_t>(y) * w + x];
        const int b = labels.at<int>(y, x);
        ASSERT_EQ(a == 0, b == 0);
        if (a == 0) continue;
        if (map[static_cast<std::size_t>(a)] < 0) map[static_cast<std::size_t>(a)] = b;
        ASSERT_EQ(map[static_cast<std::size_t>(a)], b);
      }
    }
    for (int a = 1; a <= n; ++a) {
      const int b = map[static_cast<std::size_t>(a)];
      const auto& c = lab.component(a);
      EXPECT_EQ(c.area, stats.at<int>(b, cv::CC_STAT_AREA));
      EXPECT_EQ(c.min_x, stats.at<int>(b, cv::CC_STAT_LEFT));
      EXPECT_EQ(c.min_y, stats.at<int>(b, cv::CC_STAT_TOP));
      EXPECT_NEAR(c.sum_x / c.area, centroids.at<double>(b, 0), 1e-9);
      EXPECT_NEAR(c.sum_y / c.area, centroids.at<double>(b, 1), 1e-9);
    }
  }
}

SimState state_of(const WorldSpec& w) {
  SimState st;
  for (const ObstacleSpec& o : w.obstacles)
    st.obstacles.push_back({o.p_WO, o.q_WO, Vec3::Zero(), Vec3::Zero()});
  return st;
}

// The blobs of the first frame of sensor 0 (no drones), with cut-off completion on or off.
std::vector<Blob> blobs_of(const WorldSpec& w, bool complete = true) {
  DepthSensor sensor(w, 0);
  BlobDetector det(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  det.set_complete_cut_blobs(complete);
  DepthFrame f;
  sensor.capture(state_of(w), 0, f);
  const std::span<const Blob> b = det.detect(f.z_m, {});
  return {b.begin(), b.end()};
}

TEST(BlobPipeline, MasksAreTheSliceAndForegroundTestsBitForBit) {
  // Each class mask is one cv::inRange against bounds made at construction; it must be exactly
  // Eq. 6 with the foreground test: depth > 0, near <= depth <= far (the slice's edges as
  // floats) and depth < background - margin (0.02 m + 3 b^2 / C, as a float), tried on depths
  // at and next to every edge.
  paper::Setup s;
  s.vehicle = true;
  WorldSpec w = paper::make_world(s);
  w.sensors[0].obstacle_slice = {1.925, 2.095, true};  // reaches the floor's foreground edge
  DepthSensor sensor(w, 0);
  BlobDetector det(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  const std::vector<float>& bg = sensor.background();
  auto fg_below = [](float b) {
    return b > 0 ? static_cast<float>(b - (0.02 + 3.0 * b * b / kinect_v1::kDisparityC)) : 1e9f;
  };
  constexpr float kInf = std::numeric_limits<float>::infinity();
  Xoshiro256 r(12, 1);
  std::vector<float> z(bg.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    const float edges[] = {0.0f,
                           static_cast<float>(w.sensors[0].obstacle_slice.near_m),
                           static_cast<float>(w.sensors[0].obstacle_slice.far_m),
                           static_cast<float>(w.sensors[0].vehicle_slice.near_m),
                           static_cast<float>(w.sensors[0].vehicle_slice.far_m),
                           fg_below(bg[i])};
    const float e = edges[r.next() % 6];
    const int side = static_cast<int>(r.next() % 3);
    z[i] = side == 0 ? e : std::nextafter(e, side == 1 ? -kInf : kInf);
    if (z[i] < 0.0f) z[i] = 0.0f;
  }
  det.detect(z, {});
  for (int c = 0; c < kBlobClasses; ++c) {
    const DepthSlice& sl = c == 0 ? w.sensors[0].obstacle_slice : w.sensors[0].vehicle_slice;
    const float near = static_cast<float>(sl.near_m), far = static_cast<float>(sl.far_m);
    const std::span<const std::uint8_t> m = det.mask(static_cast<BlobClass>(c));
    int wrong = 0, in = 0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const bool expected = z[i] > 0.0f && z[i] < fg_below(bg[i]) && z[i] >= near && z[i] <= far;
      wrong += (m[i] == 255) != expected || (m[i] != 0 && m[i] != 255);
      in += expected;
    }
    EXPECT_EQ(wrong, 0) << c;
    EXPECT_GT(in, 1000) << c;
  }
}

TEST(BlobPipeline, RealisticSensorDetectsEveryObstacleAndVehicleWithSmallErrors) {
  // Obstacles over the visible field (tops seen at 1.94 m cover 2.16 x 1.62 m around the centre)
  // and the vehicle, under the realistic sensor with shadows, 300 frames.
  paper::Setup s;
  s.noise = SensorNoise::Realistic;
  s.shadows = true;
  s.seed = 11;
  for (double x : {0.25, 0.7, 1.2, 1.7, 2.15})
    for (double y : {0.2, 0.9, 1.6}) s.obstacles_xy.emplace_back(x + 0.013, y - 0.007);
  s.vehicle = true;
  s.vehicle_xy = Eigen::Vector2d(0.95, 0.55);
  const WorldSpec w = paper::make_world(s);
  DepthSensor sensor(w, 0);
  BlobDetector det(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  const SimState st = state_of(w);
  DepthFrame f;
  const std::size_t n_obs = s.obstacles_xy.size();
  std::vector<int> detected(n_obs, 0);
  std::vector<double> errors;
  int vehicle_found = 0, false_blobs = 0;
  const int frames = 300;
  for (int k = 0; k < frames; ++k) {
    sensor.capture(st, k, f);
    for (const Blob& b : det.detect(f.z_m, {})) {
      const std::size_t first = b.cls == BlobClass::Obstacle ? 0 : n_obs;
      const std::size_t last = b.cls == BlobClass::Obstacle ? n_obs : n_obs + 1;
      bool matched = false;
      for (std::size_t j = first; j < last; ++j) {
        const Vec3 c = w.obstacles[j].p_WO;
        const double e = std::hypot(b.p_W.x() - c.x(), b.p_W.y() - c.y());
        if (e < 0.04) {
          matched = true;
          if (b.cls == BlobClass::Vehicle) {
            ++vehicle_found;
          } else {
            ++detected[j];
          }
          errors.push_back(e);
        }
      }
      if (!matched) ++false_blobs;
    }
  }
  for (std::size_t j = 0; j < n_obs; ++j)
    EXPECT_GE(detected[j], 0.995 * frames) << "obstacle " << j;
  EXPECT_GE(vehicle_found, 0.995 * frames);
  EXPECT_EQ(false_blobs, 0);
  std::sort(errors.begin(), errors.end());
  const double p95 = errors[static_cast<std::size_t>(0.95 * (errors.size() - 1))];
  EXPECT_LE(p95, 0.012);
  RecordProperty("p95_centroid_error_mm", std::to_string(p95 * 1000));
}

TEST(BlobPipeline, EmptyFloorGivesNoBlobsIn300Frames) {
  paper::Setup s;
  s.noise = SensorNoise::Realistic;
  s.shadows = true;
  s.seed = 5;
  const WorldSpec w = paper::make_world(s);
  DepthSensor sensor(w, 0);
  BlobDetector det(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  SimState st;
  DepthFrame f;
  int blobs = 0;
  for (int k = 0; k < 300; ++k) {
    sensor.capture(st, k, f);
    blobs += static_cast<int>(det.detect(f.z_m, {}).size());
  }
  EXPECT_EQ(blobs, 0);
}

TEST(BlobPipeline, SelfFilterRemovesAKnownDroneOnly) {
  paper::Setup s;
  s.obstacles_xy = {Eigen::Vector2d(0.8, 0.9), Eigen::Vector2d(1.6, 0.9)};
  const WorldSpec w = paper::make_world(s);
  DepthSensor sensor(w, 0);
  BlobDetector det(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  DepthFrame f;
  sensor.capture(state_of(w), 0, f);
  EXPECT_EQ(det.detect(f.z_m, {}).size(), 2u);  // obstacles only: side faces are dropped
  planner::AgentState self;
  self.p_W = w.obstacles[0].p_WO;  // a "drone" where the first box is
  self.radius = 0.1;
  const auto blobs = det.detect(f.z_m, std::span(&self, 1));
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].p_W.x(), 1.6, 0.01);
}

TEST(BlobPipeline, BackProjectionAndAreaAtTheCentre) {
  // A 20 cm box under the camera: centroid back-projects onto its centre, area is 400 cm^2.
  paper::Setup s;
  s.obstacle_side = 0.2;
  s.obstacles_xy = {Eigen::Vector2d(1.2, 0.9)};
  const WorldSpec w = paper::make_world(s);
  const std::vector<Blob> blobs = blobs_of(w);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].depth, 1.94, 1e-4);
  EXPECT_NEAR(blobs[0].p_W.x(), 1.2, 0.002);
  EXPECT_NEAR(blobs[0].p_W.y(), 0.9, 0.002);
  EXPECT_NEAR(blobs[0].p_W.z(), 0.16, 1e-4);
  // 60 x 60 px: edges at .32 and .68 of a pixel round the 59.4 px side up.
  EXPECT_NEAR(blobs[0].area_m2 / 0.04, 1.0, 0.03);
}

// The obstacle blob of w's first frame, found with cut-off completion on or off.
Blob first_obstacle_blob(const WorldSpec& w, bool complete) {
  for (const Blob& b : blobs_of(w, complete))
    if (b.cls == BlobClass::Obstacle) return b;
  ADD_FAILURE() << "no obstacle blob";
  return {};
}

TEST(BlobPipeline, ABallsPositionIsItsTopAboveItsCentre) {
  // A 20 cm ball on the floor 0.78 m off the optical axis: its blob (cap and flank down to the
  // slice's far edge) has a centroid pulled toward the axis; its top surface lies above its
  // centre.
  WorldSpec w = paper::make_world({});
  w.sensors[0].obstacle_slice = {1.85, 2.05, true};
  ObstacleSpec ball;
  ball.shape = ShapeKind::Sphere;
  ball.radius = 0.1;
  ball.p_WO = Vec3(0.55, 0.45, 0.1);
  ball.mass = 0.0;
  ball.geometry = derive_shape_geometry(ball, w.meshes);
  w.obstacles.push_back(ball);
  const Blob b = first_obstacle_blob(w, true);
  const double top_error = std::hypot(b.p_W.x() - 0.55, b.p_W.y() - 0.45);
  EXPECT_LT(top_error, 0.005);
  EXPECT_NEAR(b.p_W.z(), 0.2, 0.005);  // the ball's top
  // Algorithm 8's centroid at the median depth, for comparison: centimetres off.
  const DepthSensor sensor(w, 0);
  const Vec3 naive_W = sensor.pose_WC() * back_project(sensor.intrinsics(), b.u, b.v, b.depth);
  const double naive_error = std::hypot(naive_W.x() - 0.55, naive_W.y() - 0.45);
  EXPECT_GT(naive_error, 4 * top_error);
  RecordProperty("top_error_mm", std::to_string(1000 * top_error));
  RecordProperty("centroid_error_mm", std::to_string(1000 * naive_error));
}

TEST(BlobPipeline, ABoxCutByTheImageEdgeIsCompleted) {
  // A 20 cm box at x = 0.15 m: the image's left edge crosses its top (1.94 m away) at
  // x = 0.122 m, so a third of it is out of view.
  paper::Setup s;
  s.obstacle_side = 0.2;
  s.obstacles_xy = {Eigen::Vector2d(0.15, 0.9)};
  const WorldSpec w = paper::make_world(s);
  const Blob cut = first_obstacle_blob(w, false);
  const Blob done = first_obstacle_blob(w, true);
  EXPECT_TRUE(cut.touches_border);
  EXPECT_FALSE(cut.completed);
  EXPECT_GT(cut.p_W.x() - 0.15, 0.03);  // the visible part's centre: 0.186 m
  EXPECT_TRUE(done.completed);
  EXPECT_NEAR(done.p_W.x(), 0.15, 0.004);
  EXPECT_NEAR(done.p_W.y(), 0.9, 0.004);
  EXPECT_EQ(done.area_px, cut.area_px);  // the pixels as seen
  EXPECT_NEAR(done.area_m2 / 0.04, 1.0, 0.15);
  EXPECT_LT(cut.area_m2 / 0.04, 0.8);
}

TEST(BlobPipeline, TheVehicleAtTheVerifyStartIsCompleted) {
  // Fig. 11's start, x = 10.5 cm: the vehicle's top (2.00 m away) is visible from x = 8.85 cm,
  // its 5 cm disc is cut by 0.85 cm.
  paper::Setup s;
  s.vehicle = true;
  s.vehicle_xy = Eigen::Vector2d(0.105, 0.9);
  const WorldSpec w = paper::make_world(s);
  const std::vector<Blob> blobs = blobs_of(w);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].cls, BlobClass::Vehicle);
  EXPECT_TRUE(blobs[0].completed);
  // Across the cut edge the centre comes from the bounding box (complete_cut_region): its inner
  // side and half its length along the edge are whole pixels, so up to 1.5 px (5.2 mm at
  // 2.00 m) off; along the edge the centroid is not completed, 3 mm.
  EXPECT_NEAR(blobs[0].p_W.x(), 0.105, 0.0055);
  EXPECT_NEAR(blobs[0].p_W.y(), 0.9, 0.003);
}

TEST(CutRegion, CompletesOnlyWhatOneEdgeCuts) {
  double u = 5.0, v = 30.0, a = 100.0;
  // Touching x = 0, 10 px across, 40 px along: a disc of 40 px, centre 20 px from the inner side.
  EXPECT_TRUE(complete_cut_region(u, v, a, 0, 10, 9, 49, 640, 480));
  EXPECT_DOUBLE_EQ(u, 10.0 - 20.0);
  EXPECT_DOUBLE_EQ(a, 400.0);
  // The right edge.
  u = 635.0;
  a = 100.0;
  EXPECT_TRUE(complete_cut_region(u, v, a, 630, 10, 639, 49, 640, 480));
  EXPECT_DOUBLE_EQ(u, 650.0);
  // Whole, at a corner, or longer across the edge than along it: unchanged.
  u = 5.0;
  a = 100.0;
  EXPECT_FALSE(complete_cut_region(u, v, a, 100, 10, 109, 49, 640, 480));
  EXPECT_FALSE(complete_cut_region(u, v, a, 0, 0, 9, 49, 640, 480));
  EXPECT_FALSE(complete_cut_region(u, v, a, 0, 10, 49, 19, 640, 480));
  EXPECT_DOUBLE_EQ(u, 5.0);
  EXPECT_DOUBLE_EQ(a, 100.0);
}

}  // namespace
}  // namespace cmasim::perception
