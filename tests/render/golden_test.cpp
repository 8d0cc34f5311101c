// Golden images of tiny scenes. Regenerate with CMASIM_UPDATE_GOLDEN=1 (then inspect them).
// Tolerance: llvmpipe is bit-identical run to run, but other Mesa versions and CPUs rasterise
// edges slightly differently, so compare with a mean (< 1 level) and an outlier bound (< 0.04% of
// pixels unexplained by a one-pixel shift), not exactly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cmasim/render/camera.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/renderer.hpp"
#include "test_scenes.hpp"

namespace cmasim::render {
namespace {

const std::string kGoldenDir = CMASIM_SOURCE_DIR "/tests/data/golden";

struct Diff {
  double mean = 0.0;      // mean absolute difference per channel [0, 255]
  double outliers = 0.0;  // fraction of pixels unlike every golden pixel within one pixel
};

int channel_diff(const RgbaImage& a, int ax, int ay, const RgbaImage& b, int bx, int by) {
  int worst = 0;
  for (int k = 0; k < 3; ++k)
    worst = std::max(worst, std::abs(int(a.at(ax, ay)[k]) - int(b.at(bx, by)[k])));
  return worst;
}

// An edge moved by one pixel (another rasteriser) is forgiven; a missing or misplaced object is
// not: a pixel is an outlier if no golden pixel in its 3x3 neighbourhood is within 48 levels.
Diff compare(const RgbaImage& a, const RgbaImage& b) {
  Diff d;
  if (a.width != b.width || a.height != b.height) return {255.0, 1.0};
  long long sum = 0, bad = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      for (int k = 0; k < 3; ++k) sum += std::abs(int(a.at(x, y)[k]) - int(b.at(x, y)[k]));
      int best = 255;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int bx = x + dx, by = y + dy;
          if (bx < 0 || by < 0 || bx >= b.width || by >= b.height) continue;
          best = std::min(best, channel_diff(a, x, y, b, bx, by));
        }
      }
      bad += best > 48;
    }
  }
  d.mean = double(sum) / (3.0 * a.width * a.height);
  d.outliers = double(bad) / (a.width * a.height);
  return d;
}

void check_golden(const std::string& name, const RgbaImage& img) {
  const std::string path = kGoldenDir + "/" + name + ".png";
  const char* update = std::getenv("CMASIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::filesystem::create_directories(kGoldenDir);
    write_png(path, img, 9);
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing: run with CMASIM_UPDATE_GOLDEN=1";
  const RgbaImage golden = read_png(path);
  const Diff d = compare(img, golden);
  std::cout << name << ": mean abs diff " << d.mean << ", outlier fraction " << d.outliers << '\n';
  EXPECT_LT(d.mean, 1.0) << name;
  EXPECT_LT(d.outliers, 0.0004) << name;
  if (d.mean >= 1.0 || d.outliers >= 0.0004) {
    write_png(testing::TempDir() + "/" + name + ".actual.png", img);
  }
}

RgbaImage draw(const WorldSpec& w, const SimState& s, const Camera& cam, int W, int H) {
  Renderer r(w);
  r.trails().observe(s);
  r.render(s, cam, W, H);
  RgbaImage img;
  r.read_color(img);
  return img;
}

TEST(Golden, SmallWorldOverview) {
  const WorldSpec w = test::small_world();
  const SimState s = test::initial_state(w);
  check_golden("small_overview_128x96", draw(w, s, overview_camera(w, 128.0 / 96.0), 128, 96));
}

TEST(Golden, SmallWorldTop) {
  const WorldSpec w = test::small_world();
  SimState s = test::initial_state(w);
  check_golden("small_top_128x96", draw(w, s, top_camera(w, 128.0 / 96.0), 128, 96));
}

TEST(Golden, SmallWorldFollowWithTrail) {
  const WorldSpec w = test::small_world();
  SimState s = test::initial_state(w);
  Renderer r(w);
  // Fly community alpha 1 m along +x, tilted, leaving a trail.
  for (int k = 0; k <= 10; ++k) {
    s.t = 0.1 * k;
    for (int d = 0; d < 2; ++d) s.drones[d].p_WB = w.drones[d].start_W + Vec3(0.1 * k, 0.05 * k, 0);
    r.trails().observe(s);
  }
  s.drones[0].q_WB = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
  r.render(s, follow_camera(w, s, 0), 64, 48);
  RgbaImage img;
  r.read_color(img);
  check_golden("small_follow_64x48", img);
}

TEST(Golden, ComparisonCatchesAMissingObstacleOrDrone) {
  const std::string path = kGoldenDir + "/small_overview_128x96.png";
  ASSERT_TRUE(std::filesystem::exists(path));
  const RgbaImage golden = read_png(path);
  WorldSpec w = test::small_world();
  w.obstacles.erase(w.obstacles.begin());  // the sphere
  const Diff no_sphere =
      compare(draw(w, test::initial_state(w), overview_camera(w, 128.0 / 96.0), 128, 96), golden);
  EXPECT_GT(no_sphere.outliers, 0.0004);
  w = test::small_world();
  w.drones.pop_back();  // a disc drone
  const Diff no_drone =
      compare(draw(w, test::initial_state(w), overview_camera(w, 128.0 / 96.0), 128, 96), golden);
  EXPECT_GT(no_drone.outliers, 0.0004) << no_drone.outliers * 128 * 96 << " px";
}

TEST(Golden, RenderingIsDeterministicAndSizesCanChange) {
  const WorldSpec w = test::small_world();
  const SimState s = test::initial_state(w);
  Renderer r(w);
  RgbaImage a, b, c;
  r.render(s, overview_camera(w, 4.0 / 3.0), 64, 48);
  r.read_color(a);
  r.render(s, overview_camera(w, 2.0), 100, 50);  // rebinding to another size
  r.read_color(c);
  EXPECT_EQ(c.width, 100);
  EXPECT_EQ(c.height, 50);
  r.render(s, overview_camera(w, 4.0 / 3.0), 64, 48);
  r.read_color(b);
  EXPECT_EQ(a.rgba, b.rgba);
}

}  // namespace
}  // namespace cmasim::render
