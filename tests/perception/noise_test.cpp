// The disparity noise model: level spacing, sigma against Khoshelham & Oude Elberink, bias,
// determinism; the sensor's fast noise and shadow passes against their pixel-by-pixel forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include "cmasim/perception/depth_renderer.hpp"
#include "cmasim/perception/depth_sensor.hpp"
#include "cmasim/perception/paper_setup.hpp"

namespace cmasim::perception {
namespace {

TEST(DisparityNoise, AdjacentLevelsAreZSquaredOverCApartWithinOnePercent) {
  const DisparityNoise n(kinect_v1::kDisparityC, kinect_v1::kDisparitySigma, 0.37);
  for (double z : {1.0, 1.94, 2.10, 3.0, 3.9}) {
    // Every level near z: the quantised values of a fine sweep.
    std::set<double> levels;
    for (double d = -0.2; d <= 0.2; d += 1e-4) levels.insert(n.quantise(z + d));
    ASSERT_GT(levels.size(), 3u);
    std::vector<double> l(levels.begin(), levels.end());
    for (std::size_t i = 1; i < l.size(); ++i) {
      const double zz = 0.5 * (l[i] + l[i - 1]);
      EXPECT_NEAR((l[i] - l[i - 1]) / (zz * zz / kinect_v1::kDisparityC), 1.0, 0.01) << z;
    }
  }
  EXPECT_NEAR(n.step_at(1.94), 0.0109, 0.0002);
  EXPECT_NEAR(n.step_at(2.10), 0.0128, 0.0002);
}

TEST(NormalTable, HasUnitVarianceAndZeroMean) {
  NormalTable t;
  Xoshiro256 r(5, 1);
  double s = 0, s2 = 0;
  const int n = 2'000'000;
  for (int i = 0; i < n; ++i) {
    const double x = t(static_cast<std::uint32_t>(r.next()));
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(s2 / n), 1.0, 0.004);  // measured 0.998: clipped tails
}

// A flat wall at depth z, facing the sensor, fills the image: sigma and bias of the readings.
void wall_statistics(double z, std::uint64_t seed, double& sigma, double& bias, double& step) {
  WorldSpec w;
  w.name = "wall";
  w.duration = 1;
  w.arena.size = Vec3(20, 20, 5);
  SensorSpec s;
  s.name = "k";
  s.position_W = Vec3(10, 10, z);  // looking down at the floor: a wall at depth z
  s.look_at_W = Vec3(10, 10, 0);
  s.noise = SensorNoise::Realistic;
  s.shadows = false;
  s.seed = seed;
  w.sensors.push_back(s);
  DepthSensor sensor(w, 0);
  SimState st;
  DepthFrame f;
  double sum = 0, sum2 = 0;
  long n = 0;
  for (int frame = 0; frame < 4; ++frame) {
    sensor.capture(st, frame, f);
    for (float v : f.z_m) {
      if (v == 0.0f) continue;
      sum += v - z;
      sum2 += (v - z) * (v - z);
      ++n;
    }
  }
  bias = sum / n;
  sigma = std::sqrt(sum2 / n - bias * bias);
  step = sensor.noise().step_at(z);
}

TEST(DisparityNoise, WallSigmaFollowsKhoshelhamWithinTenPercentAndBiasBelowATenthStep) {
  for (double z : {1.0, 2.0, 3.0}) {
    for (std::uint64_t seed : {1u, 2u, 77u}) {
      double sigma, bias, step;
      wall_statistics(z, seed, sigma, bias, step);
      const double expected = 1.425e-3 * z * z;
      EXPECT_NEAR(sigma / expected, 1.0, 0.10) << "z " << z << " seed " << seed;
      EXPECT_LE(std::abs(bias), 0.1 * step) << "z " << z << " seed " << seed;
    }
  }
}

TEST(DisparityNoise, SameSeedSameFramesOtherSeedOtherFrames) {
  paper::Setup s;
  s.noise = SensorNoise::Realistic;
  s.shadows = true;
  s.obstacles_xy = {Eigen::Vector2d(1.0, 1.0)};
  const WorldSpec w1 = paper::make_world(s);
  s.seed = 2;
  const WorldSpec w2 = paper::make_world(s);
  DepthSensor a(w1, 0), b(w1, 0), c(w2, 0);
  SimState st;
  st.obstacles.push_back({w1.obstacles[0].p_WO, Quat::Identity(), Vec3::Zero(), Vec3::Zero()});
  DepthFrame fa, fb, fc, fa2;
  a.capture(st, 3, fa);
  b.capture(st, 5, fb);
  b.capture(st, 3, fb);  // out of order: frame 3 is still frame 3
  c.capture(st, 3, fc);
  a.capture(st, 4, fa2);
  EXPECT_EQ(fa.z_m, fb.z_m);
  EXPECT_NE(fa.z_m, fc.z_m);
  EXPECT_NE(fa.z_m, fa2.z_m);
}

// The number of values whose bits differ.
int differing_bits(const std::vector<float>& a, const std::vector<float>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(float)) != 0;
  return n;
}

TEST(DisparityNoise, SensorNoiseIsMeasurePixelByPixelBitForBit) {
  // apply_noise reads the levels from a table and works in blocks; it must give exactly what
  // DisparityNoise::measure gives for each pixel with the deviate of its half of each draw.
  // Depths over the whole range and beyond (levels outside the table: nearer than 4.2 cm, or
  // so far that the disparity goes negative), and no returns.
  paper::Setup s;
  s.noise = SensorNoise::Realistic;
  const WorldSpec w = paper::make_world(s);
  DepthSensor sensor(w, 0);
  Xoshiro256 r(9, 2);
  std::vector<float> z(640 * 480 + 3);  // not a multiple of the block, odd
  for (float& v : z) {
    const double u = r.uniform01();
    v = u < 0.1    ? 0.0f
        : u < 0.15 ? static_cast<float>(r.uniform(0.001, 0.06))
        : u < 0.2  ? static_cast<float>(r.uniform(300.0, 3000.0))
                   : static_cast<float>(r.uniform(0.3, 12.0));
  }
  std::vector<float> expected = z;
  const NormalTable normal;
  Xoshiro256 ra = frame_stream(4, 7), rb = frame_stream(4, 7);
  for (std::size_t i = 0; i < expected.size(); i += 2) {
    const std::uint64_t bits = ra.next();
    for (std::size_t j = i; j < i + 2 && j < expected.size(); ++j) {
      const float n = normal(static_cast<std::uint32_t>(j == i ? bits : bits >> 32));
      if (expected[j] > 0.0f)
        expected[j] = static_cast<float>(sensor.noise().measure(expected[j], n));
    }
  }
  sensor.apply_noise(z, rb);
  EXPECT_EQ(differing_bits(z, expected), 0);
  EXPECT_EQ(ra.next(), rb.next());  // the same draws consumed
}

TEST(ProjectorShadow, SensorShadowsAreTheDirectProjectionBitForBit) {
  // apply_shadows projects a row at a time (vectorised); it must give exactly what projecting
  // each pixel through Eigen gives: p = R (Z ray) + t, pixel floor(cx + fx x / z), lit if the
  // projector's depth there is not nearer than z by 0.01 + 0.01 z.
  paper::Setup s;
  s.shadows = true;
  s.obstacle_side = 0.2;
  s.obstacles_xy = {Eigen::Vector2d(1.2, 0.9), Eigen::Vector2d(0.4, 0.4),
                    Eigen::Vector2d(2.3, 1.7)};
  const WorldSpec w = paper::make_world(s);
  DepthSensor sensor(w, 0);
  SimState st;
  for (const ObstacleSpec& o : w.obstacles)
    st.obstacles.push_back({o.p_WO, o.q_WO, Vec3::Zero(), Vec3::Zero()});
  const Intrinsics k = sensor.intrinsics(), kp = sensor.projector_intrinsics();
  auto camera = make_depth_renderer(w, k);
  auto projector = make_depth_renderer(w, kp);
  std::vector<float> z(640 * 480), pz(static_cast<std::size_t>(kp.width) * kp.height);
  camera->render(st, sensor.pose_WC(), z);
  Xoshiro256 r(3, 3);
  for (float& v : z) {  // holes, and depths no projector pixel sees
    const double u = r.uniform01();
    if (u < 0.02) v = 0.0f;
    if (u > 0.99) v = static_cast<float>(r.uniform(0.01, 20.0));
  }
  for (double angle : {0.0, 3e-4, -7e-4, 0.2}) {
    Eigen::Isometry3d T_WP = sensor.projector_pose_WP();
    T_WP.linear() = T_WP.linear() * Eigen::AngleAxisd(angle, Vec3::UnitY()).matrix();
    projector->render(st, T_WP, pz);
    std::vector<float> expected = z;
    const Eigen::Isometry3d T_PC = T_WP.inverse() * sensor.pose_WC();
    const Eigen::Matrix3d R = T_PC.linear();
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        float& zc = expected[static_cast<std::size_t>(y) * k.width + x];
        if (zc <= 0.0f) continue;
        const Vec3 ray((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0);
        const Vec3 p = R * (static_cast<double>(zc) * ray) + T_PC.translation();
        const double up = std::floor(kp.cx + kp.fx * p.x() / p.z());
        const double vp = std::floor(kp.cy + kp.fy * p.y() / p.z());
        if (!(p.z() > 0.0 && up >= 0 && up < kp.width && vp >= 0 && vp < kp.height)) {
          zc = 0.0f;
          continue;
        }
        const double zp =
            pz[static_cast<std::size_t>(vp) * kp.width + static_cast<std::size_t>(up)];
        if (zp <= 0.0 || zp < p.z() - (0.01 + 0.01 * p.z())) zc = 0.0f;
      }
    }
    std::vector<float> got = z;
    sensor.apply_shadows(got, pz, T_WP);
    EXPECT_EQ(differing_bits(got, expected), 0) << angle;
    EXPECT_NE(differing_bits(got, z), 0) << angle;  // some shadows were cast
  }
}

TEST(ProjectorShadow, StripBesideASixteenCentimetreObstacleIsAboutOnePointSevenPixelsAway) {
  // 1.70 px = fx b (1/1.94 - 1/2.10); on the side away from the projector (-x_C, smaller u).
  double total = 0;
  int rows = 0;
  bool wrong_side = false;
  for (int k = 0; k < 16; ++k) {  // frames (the projector's sub-pixel phase) and placements
    paper::Setup s;
    s.obstacle_side = 0.20;
    s.shadows = true;
    s.obstacles_xy = {Eigen::Vector2d(1.2 + k * 0.00042, 0.9 + k * 0.0003)};
    const WorldSpec w = paper::make_world(s);
    DepthSensor sensor(w, 0);
    SimState st;
    st.obstacles.push_back({w.obstacles[0].p_WO, Quat::Identity(), Vec3::Zero(), Vec3::Zero()});
    DepthFrame f;
    sensor.capture(st, k, f);
    for (int y = 0; y < 480; ++y) {
      int left = 0, right = 0, top = 0;
      for (int x = 0; x < 640; ++x) {
        top += std::abs(f.at(x, y) - 1.94f) < 1e-3f;
        if (f.at(x, y) != 0.0f) continue;
        (x < 320 ? left : right) += 1;
      }
      if (top == 0) continue;  // rows beside the obstacle only
      if (right > 0) wrong_side = true;
      total += left;
      ++rows;
    }
  }
  EXPECT_FALSE(wrong_side);
  EXPECT_NEAR(total / rows, 1.70, 0.5);
  RecordProperty("shadow_strip_px", std::to_string(total / rows));
}

}  // namespace
}  // namespace cmasim::perception
